// impedance-lab-cli: runs scenarios headless (see `impedance-lab-cli --help`).
#include "cli.h"

int main(int argc, char** argv) { return implab::cli::main(argc, argv); }
