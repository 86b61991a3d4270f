#include "implab/sweep_job.h"

namespace implab {

SweepJob::SweepJob(SweepSpec spec, SweepOptions opts) : spec_(std::move(spec)) {
  total_ = sweepSelectedCount(spec_, opts.begin, opts.end);
  opts.cancel = &cancel_;
  opts.on_row = [this](const SweepRow& row) {
    std::lock_guard<std::mutex> lk(mtx_);
    rows_.push_back(row);
  };
  opts.on_progress = [this](long done, long total) {
    done_ = done;
    total_ = total;
  };
  thread_ = std::thread([this, opts] {
    try {
      runSweep(spec_, opts);
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> lk(mtx_);
      error_ = e.what();
    }
    finished_ = true;
  });
}

SweepJob::~SweepJob() {
  cancel_ = true;
  thread_.join();
}

std::vector<SweepRow> SweepJob::drain() {
  std::vector<SweepRow> out;
  std::lock_guard<std::mutex> lk(mtx_);
  out.swap(rows_);
  return out;
}

std::string SweepJob::error() const {
  std::lock_guard<std::mutex> lk(mtx_);
  return error_;
}

}  // namespace implab
