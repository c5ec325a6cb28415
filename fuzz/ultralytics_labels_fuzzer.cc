// libFuzzer harness: the ultralytics --save-txt label reader. It reads a folder, so each input
// becomes the one label file of a per-process scratch folder.
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "fuzz_harness.h"
#include "mvtrack/io/ultralytics_labels.h"

void FuzzOne(const std::string& bytes) {
  static const std::filesystem::path folder =
      std::filesystem::temp_directory_path() / ("mvtrack_fuzz_labels_" + std::to_string(getpid()));
  std::filesystem::create_directories(folder);
  {
    std::ofstream(folder / "video_1.txt", std::ios::binary | std::ios::trunc) << bytes;
  }
  mvtrack::UltralyticsImportOptions options;
  options.class_names = {"plate", "butter", "cup-coffee"};
  options.image_width_px = 1280;
  options.image_height_px = 720;
  mvtrack::ReadUltralyticsLabels(folder, options);
}
