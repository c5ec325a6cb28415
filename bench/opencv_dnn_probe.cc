// Loads each given model (path, then size "W" or "WxH") with OpenCV DNN, runs 1 warm-up
// and 3 timed inferences, prints OK/FAIL with the error. Evidence for docs/detection_runtime.md;
// built by scripts/bench_detection.sh, not by CMake.
#include <opencv2/dnn.hpp>
#include <opencv2/core.hpp>
#include <chrono>
#include <iostream>
int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    std::string p = argv[i];
    std::string s = argv[++i]; int sz = std::stoi(s); int szh = s.find("x") != std::string::npos ? std::stoi(s.substr(s.find("x")+1)) : sz;
    try {
      cv::dnn::Net net = cv::dnn::readNetFromONNX(p);
      cv::Mat img(szh, sz, CV_8UC3, cv::Scalar(114,114,114));
      cv::randu(img, 0, 255);
      cv::Mat blob = cv::dnn::blobFromImage(img, 1/255.0, cv::Size(), cv::Scalar(), true, false);
      net.setInput(blob);
      cv::Mat out = net.forward();
      auto t0 = std::chrono::steady_clock::now();
      int reps = 3;
      for (int r = 0; r < reps; ++r) { net.setInput(blob); out = net.forward(); }
      double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() / reps;
      std::cout << p << ": OK shape [" << out.size[0] << "," << out.size[1] << "," << out.size[2] << "] " << ms << " ms/frame\n";
    } catch (const cv::Exception& e) {
      std::cout << p << ": FAIL " << e.what() << "\n";
    }
  }
}
