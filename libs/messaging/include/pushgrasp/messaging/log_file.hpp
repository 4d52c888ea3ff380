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
  std::uint64_t position() const { return pos_; }     // where the next event would start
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

/// Appends events to an LCM log (an experience file), one write(2) per event under an exclusive
/// lock, so a process that dies between events leaves whole events only and two appenders do not
/// interleave. The target is opened with O_APPEND | O_NOFOLLOW and must be a regular file
/// (created if missing; a symlink, device, FIFO or folder is refused without blocking; so is a
/// file that is not an LCM log). Whatever follows the last whole event (an event cut short by a
/// writer that died mid-event, or damage) is cut off when the file is opened. A write that fails or is cut short (a
/// full disk, a file-size limit) is cut back to the last whole event and throws
/// std::runtime_error ("cannot append to FILE: reason"); the appender stays usable.
class LogAppender {
 public:
  /// Throws std::invalid_argument ("cannot append to FILE: reason").
  explicit LogAppender(const std::filesystem::path& file);
  ~LogAppender();
  LogAppender(const LogAppender&) = delete;
  LogAppender& operator=(const LogAppender&) = delete;
  /// Appends `ev` (its eventnum is replaced by the file's running count).
  void append(LogEvent ev);
  /// Whole events in the file when it was opened (after a cut-short tail was removed).
  int eventsAtOpen() const { return events_at_open_; }
  /// Damaged stretches between whole events when it was opened (kept: the reader skips them).
  int damagedAtOpen() const { return damaged_at_open_; }
  /// Bytes after the last whole event removed when the file was opened.
  std::uint64_t tailRemoved() const { return tail_removed_; }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  int fd_ = -1;
  std::int64_t next_eventnum_ = 0;
  int events_at_open_ = 0, damaged_at_open_ = 0;
  std::uint64_t tail_removed_ = 0;
};

}  // namespace pushgrasp::messaging
