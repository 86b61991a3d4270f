#pragma once

namespace implab::cli {

// Exit codes: 0 ran, 2 bad input (nothing written), 3 the simulation diverged, 4 an output file
// could not be written (disk full, ...; no partial file is left), 5 `run --compare` found an error
// against the reference above --tolerance-m (positions) or --tolerance-n (forces).
constexpr int kExitOk = 0;
constexpr int kExitBadInput = 2;
constexpr int kExitDiverged = 3;
constexpr int kExitWriteFailed = 4;
constexpr int kExitToleranceExceeded = 5;

int main(int argc, char** argv);

}  // namespace implab::cli
