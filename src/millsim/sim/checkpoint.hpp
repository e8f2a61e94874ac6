// Checkpoints: the complete state of a run (every part: the systems, the couplings with their
// contact histories, the observers' accumulators, schedules and output positions), written in a
// versioned, checksummed binary file (io/binary.hpp) so that `millsim run --resume DIR` continues
// the run with the same results as if it had never stopped.
//
// Files in the run folder: checkpoint.bin (the latest) and checkpoint.prev.bin (the one before).
// checkpoint.bin is replaced atomically (temp file, fsync, rename), so a crash or a full disk
// while writing leaves the previous checkpoint in place; the previous one is kept as well, in case
// the latest is damaged later.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "millsim/config/config.hpp"
#include "millsim/sim/part.hpp"

namespace millsim::sim {

// 12: the run as parts (systems, couplings, observers), each saving its own state.
inline constexpr std::uint32_t kCheckpointFormatVersion = 12;
inline constexpr const char* kCheckpointFile = "checkpoint.bin";
inline constexpr const char* kPreviousCheckpointFile = "checkpoint.prev.bin";

// One part's state, as the part wrote it (sim/part.hpp).
struct CheckpointPart {
  std::string name;
  std::string bytes;
};

// The step loop's own state.
struct RunClock {
  long long step = 0;        // run steps done
  int restarts = 0;          // how often the run was resumed
  double wall_time_s = 0.0;  // wall-clock time of the run's parts before this one
  double next_checkpoint_s = 0.0;
};

struct Checkpoint {
  std::string millsim_version;
  std::filesystem::path scenario_source;  // the scenario file the run started from
  std::string scenario_text;              // its canonical text (every key)
  double time_s = 0.0;
  RunClock clock;
  std::vector<CheckpointPart> parts;  // in the run's order

  bool has(const std::string& part) const;
  // The part's bytes; throws millsim::Error when the checkpoint has no such part.
  const std::string& bytes_of(const std::string& part) const;
};

// Saves a part into the checkpoint, and restores it from there (the part's bytes must be read
// to their end). source names the file in messages.
void save_part(Checkpoint& c, const Part& part);
void load_part(const Checkpoint& c, Part& part, const std::string& source = "the checkpoint");

// The checkpoint files of a rank: checkpoint.bin and checkpoint.prev.bin for rank 0 (and a run on
// one rank), checkpoint.rank<r>.bin and checkpoint.rank<r>.prev.bin for rank r of a run over
// several (each rank writes its own state, all in the run folder).
std::string checkpoint_file_name(int rank, bool previous = false);

// Writes dir/checkpoint.bin crash-safely, keeping the former one as checkpoint.prev.bin (rank r:
// the rank's files).
void write_checkpoint(const std::filesystem::path& dir, const Checkpoint& checkpoint, int rank = 0);
// Reads one checkpoint file; throws millsim::Error saying what is wrong with it.
Checkpoint read_checkpoint(const std::filesystem::path& file);
// The latest readable checkpoint of a run folder: checkpoint.bin, or checkpoint.prev.bin when the
// former is missing or damaged (a warning names the reason). Throws millsim::Error when neither
// can be read.
// With previous_only, the previous checkpoint alone (the ranks of a run fall back together when
// their latest ones are of different steps).
Checkpoint read_latest_checkpoint(const std::filesystem::path& dir, int rank = 0,
                                  bool previous_only = false);

// The keys a resumed run may change with --set (none changes the physics of what is already
// simulated): the end time, the thread count, the progress and checkpoint intervals.
const std::vector<std::string>& resumable_keys();

// The scenario of a resumed run: the checkpoint's own, with the overrides applied. An override of
// any other key than resumable_keys() is an InputError.
config::Config resume_config(const Checkpoint& checkpoint,
                             const std::vector<std::string>& overrides);

}  // namespace millsim::sim
