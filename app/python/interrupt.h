// Ctrl+C during a long C++ call that released the GIL: polled from the C++ loop, it takes the GIL
// at most every 0.1 s to let Python run its signal handlers.
#pragma once

#include <pybind11/pybind11.h>

#include <chrono>

namespace implab::python {

class InterruptPoll {
 public:
  // True once a signal handler raised (KeyboardInterrupt): the error stays set in this thread, to
  // be raised with `throw pybind11::error_already_set()` after the GIL is taken back.
  bool poll() {
    if (raised_) return true;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < std::chrono::milliseconds(100)) return false;
    last_ = now;
    pybind11::gil_scoped_acquire gil;
    raised_ = PyErr_CheckSignals() != 0;
    return raised_;
  }
  bool raised() const { return raised_; }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
  bool raised_ = false;
};

}  // namespace implab::python
