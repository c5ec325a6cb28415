#pragma once
// Stage stamps: a stage records what it was run with (its options, its inputs' sizes and
// modification times, the mvtrack version) in `<trial>/.mvtrack/<stage>.stamp`, so
// `mvtrack run` can skip a stage whose outputs exist and whose stamp still matches.

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace mvtrack {

// A fingerprint of a stage run: the stage's options as text and its input files. Inputs that
// do not exist are recorded as missing, so creating one later makes the stamp stale.
std::string StageFingerprint(const std::string& stage, const std::string& options_text,
                             const std::vector<std::filesystem::path>& inputs);

std::filesystem::path StampPath(const std::filesystem::path& trial_dir, const std::string& stage);

// True when every output exists and the stored stamp equals `fingerprint`.
bool StageIsUpToDate(const std::filesystem::path& trial_dir, const std::string& stage,
                     const std::string& fingerprint, const std::vector<std::filesystem::path>& outputs);

// Writes the stamp atomically; call after the stage's outputs are complete.
void WriteStageStamp(const std::filesystem::path& trial_dir, const std::string& stage,
                     const std::string& fingerprint);
// Removes a stage's stamp (before re-running it, so a crash leaves it stale).
void RemoveStageStamp(const std::filesystem::path& trial_dir, const std::string& stage);

// The numbers a dataset summary needs from one stage (rms_px, tracklets, frames, seconds, …),
// kept in `<trial>/.mvtrack/<stage>.summary.yaml` by the trial-folder stages themselves
// (trial_stages.h), so a trial processed by hand, by `run`/`batch` or by the Snakemake
// workflow reports the same numbers. A stage removes its summary when it starts and writes
// it only when it succeeds.
using StageSummary = std::map<std::string, std::string>;
std::filesystem::path StageSummaryPath(const std::filesystem::path& trial_dir, const std::string& stage);
void WriteStageSummary(const std::filesystem::path& trial_dir, const std::string& stage, const StageSummary& summary);
// Empty when the stage has not recorded one.
StageSummary ReadStageSummary(const std::filesystem::path& trial_dir, const std::string& stage);
void RemoveStageSummary(const std::filesystem::path& trial_dir, const std::string& stage);

}  // namespace mvtrack
