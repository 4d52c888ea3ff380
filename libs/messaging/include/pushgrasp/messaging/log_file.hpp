#pragma once
// LCM event logs (the format of lcm-logger, lcm-logplayer and Python's lcm.EventLog) read and
// written without liblcm, through core's checked file layer. Each event: the sync word
// 0xEDA1DA01, event number (int64), timestamp (int64, us), channel length (int32), data length
// (int32), all big-endian, then the channel name and the data. Every claimed length is checked
// against the bytes left in the file before anything is allocated.

#include "pushgrasp/core/util.hpp"

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace pushgrasp::messaging {

inline constexpr std::uint32_t kLogSyncWord = 0xEDA1DA01u;
inline constexpr std::size_t kLogHeaderBytes = 28;
inline constexpr std::int32_t kMaxLogChannelBytes = 255;

struct LogEvent {
  std::int64_t eventnum = 0;
  std::int64_t timestamp = 0;  // us
  std::string channel;
  std::string data;
};

/// The bytes of one event as it is stored in a log.
std::string encodeLogEvent(const LogEvent& ev);

/// Reads the events of a log one by one. A damaged stretch (a header whose sync word or lengths
/// are impossible) is skipped up to the next sync word and counted; an event cut short by the
/// end of the file is counted as truncated. The file must be a regular file (core::ReadableFile).
class LogReader {
 public:
  enum class Next { Event, End };
  explicit LogReader(const std::filesystem::path& file, std::uint64_t max_bytes = core::kMaxReadBytes);
  /// The next whole event, or End. With `resync` false the first damage throws
  /// std::invalid_argument ("FILE: corrupt LCM log at byte N: reason").
  Next next(LogEvent& ev, bool resync = true);

  std::uint64_t size() const { return file_.size(); }
  int events() const { return events_; }               // whole events returned so far
  int damaged() const { return damaged_; }             // damaged stretches skipped
  std::uint64_t skippedBytes() const { return skipped_bytes_; }
  bool truncated() const { return truncated_; }        // the last event was cut short

 private:
  // why the header at pos_ is not a whole event ("" when it is); fills ev's header fields
  std::string readHeader(LogEvent& ev, std::int32_t& chan_len, std::int32_t& data_len, bool& cut) const;
  std::uint64_t findSync(std::uint64_t from) const;

  core::ReadableFile file_;
  std::uint64_t pos_ = 0;
  int events_ = 0, damaged_ = 0;
  std::uint64_t skipped_bytes_ = 0;
  bool truncated_ = false;
};

}  // namespace pushgrasp::messaging
