#include "millsim/sim/checkpoint.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <iostream>
#include <system_error>
#include <type_traits>

#include "millsim/core/error.hpp"
#include "millsim/io/archive.hpp"
#include "millsim/io/binary.hpp"

namespace millsim::sim {

// The member lists of the checkpoint's own types (io/archive.hpp; found by argument-dependent
// lookup, so in this namespace).
template <class A, class S>
requires std::is_same_v<std::remove_const_t<S>, CheckpointPart>
void members(A& a, S& p) {
  a.field("name", p.name);
  a.field("bytes", p.bytes);
}
template <class A, class S>
requires std::is_same_v<std::remove_const_t<S>, RunClock>
void members(A& a, S& c) {
  a.field("step", c.step);
  a.field("restarts", c.restarts);
  a.field("wall_time_s", c.wall_time_s);
  a.field("next_checkpoint_s", c.next_checkpoint_s);
}
template <class A, class S>
requires std::is_same_v<std::remove_const_t<S>, Checkpoint>
void members(A& a, S& c) {
  a.field("millsim_version", c.millsim_version);
  if constexpr (A::reading) {
    std::string source;
    a.field("scenario_source", source);
    c.scenario_source = source;
  } else {
    a.field("scenario_source", c.scenario_source.string());
  }
  a.field("scenario_text", c.scenario_text);
  a.field("time_s", c.time_s);
  a.field("clock", c.clock);
  a.field("parts", c.parts);
}

bool Checkpoint::has(const std::string& part) const {
  return std::any_of(parts.begin(), parts.end(),
                     [&](const CheckpointPart& p) { return p.name == part; });
}

const std::string& Checkpoint::bytes_of(const std::string& part) const {
  for (const CheckpointPart& p : parts)
    if (p.name == part) return p.bytes;
  throw Error(fmt::format("the checkpoint has no state of the {} this scenario has", part));
}

void save_part(Checkpoint& c, const Part& part) {
  io::ByteWriter bytes;
  io::ArchiveWriter writer(bytes);
  part.save(writer);
  c.parts.push_back({part.name(), bytes.bytes()});
}

void load_part(const Checkpoint& c, Part& part, const std::string& source) {
  io::ByteReader bytes(c.bytes_of(part.name()), fmt::format("{} ({})", source, part.name()));
  io::ArchiveReader reader(bytes);
  part.load(reader);
  if (!bytes.at_end()) bytes.fail(part.name(), "data after the last field");
}

std::string checkpoint_file_name(int rank, bool previous) {
  if (rank == 0) return previous ? kPreviousCheckpointFile : kCheckpointFile;
  return fmt::format("checkpoint.rank{}{}.bin", rank, previous ? ".prev" : "");
}

void write_checkpoint(const std::filesystem::path& dir, const Checkpoint& checkpoint, int rank) {
  io::ByteWriter bytes;
  io::ArchiveWriter writer(bytes);
  writer.field("checkpoint", checkpoint);
  const std::filesystem::path latest = dir / checkpoint_file_name(rank);
  const std::filesystem::path previous = dir / checkpoint_file_name(rank, true);
  // Keep the current latest as the previous one (a hard link: checkpoint.bin never disappears).
  std::error_code ec;
  if (std::filesystem::exists(latest, ec)) {
    std::filesystem::remove(previous, ec);
    std::filesystem::create_hard_link(latest, previous, ec);
    if (ec) std::filesystem::copy_file(latest, previous, ec);  // file systems without links
  }
  io::write_container_file(latest, kCheckpointFormatVersion, bytes.bytes());
}

Checkpoint read_checkpoint(const std::filesystem::path& file) {
  const std::string payload = io::read_container_file(file, kCheckpointFormatVersion);
  io::ByteReader bytes(payload, file.string());
  io::ArchiveReader reader(bytes);
  Checkpoint c;
  reader.field("checkpoint", c);
  if (!bytes.at_end()) bytes.fail("checkpoint", "data after the last field");
  return c;
}

Checkpoint read_latest_checkpoint(const std::filesystem::path& dir, int rank, bool previous_only) {
  const std::filesystem::path latest = dir / checkpoint_file_name(rank);
  const std::filesystem::path previous = dir / checkpoint_file_name(rank, true);
  std::string why = "the ranks' latest checkpoints are of different steps";
  if (!previous_only) {
    try {
      return read_checkpoint(latest);
    } catch (const Error& e) {
      why = e.what();
    }
  }
  if (!std::filesystem::exists(previous))
    throw Error(fmt::format("cannot resume from {}: {}", dir.string(), why));
  std::cerr << "millsim: warning: " << why << "; resuming from the previous checkpoint "
            << previous.string() << "\n";
  try {
    return read_checkpoint(previous);
  } catch (const Error& e) {
    throw Error(fmt::format("cannot resume from {}: {}; and {}", dir.string(), why, e.what()));
  }
}

const std::vector<std::string>& resumable_keys() {
  static const std::vector<std::string> keys = {"run.end_time_s",
                                                "run.threads",
                                                "output.progress_interval_s",
                                                "checkpoint.interval_s",
                                                "checkpoint.wall_interval_s",
                                                "checkpoint.at_end"};
  return keys;
}

config::Config resume_config(const Checkpoint& checkpoint,
                             const std::vector<std::string>& overrides) {
  const auto& allowed = resumable_keys();
  for (const std::string& o : overrides) {
    const auto eq = o.find('=');
    std::string key = o.substr(0, eq);
    key.erase(0, key.find_first_not_of(" \t"));
    key.erase(key.find_last_not_of(" \t") + 1);
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      std::string list;
      for (const auto& k : allowed) list += (list.empty() ? "" : ", ") + k;
      throw InputError(
          key, eq == std::string::npos ? "" : o.substr(eq + 1),
          "unchanged when resuming a run (a resumed run may change only " + list + ")");
    }
  }
  return config::parse_config(checkpoint.scenario_text, checkpoint.scenario_source, overrides);
}

}  // namespace millsim::sim
