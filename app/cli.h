#pragma once

namespace implab::cli {

// Exit codes: 0 ran, 2 bad input (nothing written), 3 the simulation diverged.
constexpr int kExitOk = 0;
constexpr int kExitBadInput = 2;
constexpr int kExitDiverged = 3;

int main(int argc, char** argv);

}  // namespace implab::cli
