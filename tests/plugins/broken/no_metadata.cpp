// Not a Qt plugin at all: a shared library without plugin metadata or instance symbol.
extern "C" int s4d_broken_no_metadata_answer() {
  return 42;
}
