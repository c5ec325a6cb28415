// Loads each given TorchScript file (path, then square size) with libtorch (Debian's
// libtorch-dev), runs 1 warm-up and 3 timed inferences. The rejected backend, timed for
// docs/detection_runtime.md; built by scripts/bench_detection.sh when libtorch-dev is present.
#include <torch/script.h>
#include <chrono>
#include <iostream>
int main(int argc, char** argv) {
  torch::NoGradGuard ng;
  for (int i = 1; i < argc; ++i) {
    std::string p = argv[i]; int sz = std::stoi(std::string(argv[++i]));
    try {
      auto m = torch::jit::load(p); m.eval();
      auto x = torch::rand({1, 3, sz, sz});
      auto y = m.forward({x}).toTensor();
      auto t0 = std::chrono::steady_clock::now();
      for (int r = 0; r < 3; ++r) y = m.forward({x}).toTensor();
      double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() / 3;
      std::cout << p << ": OK " << y.sizes() << " " << ms << " ms/frame" << "\n";
    } catch (const std::exception& e) { std::cout << p << ": FAIL " << std::string(e.what()).substr(0, 300) << "\n"; }
  }
}
