// LCM event logs without liblcm: every length checked against the file before it is used.
#include "pushgrasp/messaging/log_file.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace pushgrasp::messaging {
namespace {

void putBE(std::string& out, std::uint64_t v, int bytes) {
  for (int i = bytes - 1; i >= 0; --i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}

std::uint64_t getBE(const unsigned char* p, int bytes) {
  std::uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v = (v << 8) | p[i];
  return v;
}

}  // namespace

std::string encodeLogEvent(const LogEvent& ev) {
  if (ev.channel.empty() || ev.channel.size() > static_cast<std::size_t>(kMaxLogChannelBytes))
    throw std::invalid_argument("LCM log event: channel name of " + std::to_string(ev.channel.size()) + " bytes");
  if (ev.data.size() > static_cast<std::size_t>(INT32_MAX))
    throw std::invalid_argument("LCM log event: " + std::to_string(ev.data.size()) + " bytes of data");
  std::string out;
  out.reserve(kLogHeaderBytes + ev.channel.size() + ev.data.size());
  putBE(out, kLogSyncWord, 4);
  putBE(out, static_cast<std::uint64_t>(ev.eventnum), 8);
  putBE(out, static_cast<std::uint64_t>(ev.timestamp), 8);
  putBE(out, ev.channel.size(), 4);
  putBE(out, ev.data.size(), 4);
  out += ev.channel;
  out += ev.data;
  return out;
}

LogReader::LogReader(const std::filesystem::path& file, std::uint64_t max_bytes) : file_(file, max_bytes) {}

std::string LogReader::readHeader(LogEvent& ev, std::int32_t& chan_len, std::int32_t& data_len, bool& cut) const {
  cut = false;
  const std::uint64_t left = file_.size() - pos_;
  unsigned char h[kLogHeaderBytes];
  const std::size_t got = file_.readAt(pos_, reinterpret_cast<char*>(h), std::min<std::uint64_t>(left, kLogHeaderBytes));
  if (got >= 4 && getBE(h, 4) != kLogSyncWord) return "no sync word";
  if (got < kLogHeaderBytes) {
    cut = true;
    return "an event header cut short by the end of the file";
  }
  ev.eventnum = static_cast<std::int64_t>(getBE(h + 4, 8));
  ev.timestamp = static_cast<std::int64_t>(getBE(h + 12, 8));
  chan_len = static_cast<std::int32_t>(static_cast<std::uint32_t>(getBE(h + 20, 4)));
  data_len = static_cast<std::int32_t>(static_cast<std::uint32_t>(getBE(h + 24, 4)));
  if (chan_len < 1 || chan_len > kMaxLogChannelBytes)
    return "a channel name of " + std::to_string(chan_len) + " bytes";
  if (data_len < 0) return "a data length of " + std::to_string(data_len) + " bytes";
  const std::uint64_t need = kLogHeaderBytes + static_cast<std::uint64_t>(chan_len) + static_cast<std::uint64_t>(data_len);
  if (need > left) {
    cut = true;
    return "an event claiming " + std::to_string(need) + " bytes where " + std::to_string(left) + " are left";
  }
  return "";
}

std::uint64_t LogReader::findSync(std::uint64_t from) const {
  constexpr std::size_t kChunk = 1 << 16;
  std::string buf(kChunk + 3, '\0');
  const unsigned char sync[4] = {0xED, 0xA1, 0xDA, 0x01};
  for (std::uint64_t at = from; at < file_.size(); at += kChunk) {
    const std::size_t got = file_.readAt(at, buf.data(), buf.size());
    if (got < 4) break;
    const auto* b = reinterpret_cast<const unsigned char*>(buf.data());
    const auto* hit = std::search(b, b + got, sync, sync + 4);
    if (hit != b + got) return at + static_cast<std::uint64_t>(hit - b);
    if (got < buf.size()) break;
  }
  return file_.size();
}

LogReader::Next LogReader::next(LogEvent& ev, bool resync) {
  while (pos_ < file_.size()) {
    std::int32_t chan_len = 0, data_len = 0;
    bool cut = false;
    const std::string why = readHeader(ev, chan_len, data_len, cut);
    if (why.empty()) {
      ev.channel.assign(static_cast<std::size_t>(chan_len), '\0');
      file_.readAt(pos_ + kLogHeaderBytes, ev.channel.data(), ev.channel.size());
      const bool printable = std::all_of(ev.channel.begin(), ev.channel.end(),
                                         [](char c) { return c > 0x20 && c < 0x7f; });
      if (printable) {
        ev.data.assign(static_cast<std::size_t>(data_len), '\0');
        const std::size_t got = file_.readAt(pos_ + kLogHeaderBytes + static_cast<std::uint64_t>(chan_len),
                                             ev.data.data(), ev.data.size());
        if (got != ev.data.size()) {  // the file shrank while it was read
          truncated_ = true;
          pos_ = file_.size();
          return Next::End;
        }
        pos_ += kLogHeaderBytes + static_cast<std::uint64_t>(chan_len) + static_cast<std::uint64_t>(data_len);
        ++events_;
        return Next::Event;
      }
    }
    const std::string reason = why.empty() ? std::string("a channel name that is not printable") : why;
    if (!resync)
      throw std::invalid_argument(file_.path().string() + ": corrupt LCM log at byte " + std::to_string(pos_) +
                                  ": " + reason);
    // skip to the next sync word; none left after a cut-short event: the file's tail was cut
    const std::uint64_t to = findSync(pos_ + 1);
    if (cut && to >= file_.size()) {
      truncated_ = true;
      skipped_bytes_ += file_.size() - pos_;
      pos_ = file_.size();
      break;
    }
    ++damaged_;
    skipped_bytes_ += to - pos_;
    pos_ = to;
  }
  return Next::End;
}

namespace {

// holds an exclusive flock for its scope
class FileLock {
 public:
  explicit FileLock(int fd) : fd_(fd) {
    while (::flock(fd_, LOCK_EX) != 0 && errno == EINTR) {
    }
  }
  ~FileLock() { ::flock(fd_, LOCK_UN); }
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;

 private:
  int fd_;
};

std::uint64_t sizeOf(int fd) {
  struct stat st {};
  if (::fstat(fd, &st) != 0) return 0;
  return static_cast<std::uint64_t>(st.st_size);
}

}  // namespace

LogAppender::LogAppender(const std::filesystem::path& file) : path_(file) {
  const auto refuse = [&](const std::string& why) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    throw std::invalid_argument("cannot append to " + file.string() + ": " + why);
  };
  if (file.empty()) refuse("no file name");
  struct stat st {};
  if (::lstat(file.c_str(), &st) == 0) {
    if (S_ISLNK(st.st_mode)) refuse("is a symbolic link");
    if (S_ISDIR(st.st_mode)) refuse("is a folder");
    if (!S_ISREG(st.st_mode)) refuse("not a regular file (a device, FIFO or socket)");
  }
  std::error_code ec;
  if (!file.parent_path().empty()) std::filesystem::create_directories(file.parent_path(), ec);
  // O_NONBLOCK: a FIFO planted between the check and the open must not block the process
  fd_ = ::open(file.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_NOFOLLOW | O_CLOEXEC | O_NONBLOCK, 0644);
  if (fd_ < 0) refuse(std::strerror(errno));
  if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) refuse("not a regular file (a device, FIFO or socket)");
  ::fcntl(fd_, F_SETFL, O_APPEND);  // blocking writes from here on

  const FileLock lock(fd_);
  const std::uint64_t size = sizeOf(fd_);
  if (size == 0) return;
  LogReader reader(file, UINT64_MAX);
  LogEvent ev;
  std::uint64_t whole_end = 0;
  while (reader.next(ev) == LogReader::Next::Event) whole_end = reader.position();
  if (reader.events() == 0) refuse("not an LCM log (no whole event in its " + std::to_string(size) + " bytes)");
  events_at_open_ = reader.events();
  damaged_at_open_ = reader.damaged();
  next_eventnum_ = reader.events();
  // nothing after the last whole event can be read (an event cut short, or damage): cut it off,
  // so that the next event follows a whole one
  if (whole_end < size) {
    if (::ftruncate(fd_, static_cast<off_t>(whole_end)) != 0)
      refuse(std::string("cutting off its unreadable tail: ") + std::strerror(errno));
    tail_removed_ = size - whole_end;
  }
}

LogAppender::~LogAppender() {
  if (fd_ >= 0) ::close(fd_);
}

void LogAppender::append(LogEvent ev) {
  ev.eventnum = next_eventnum_;
  const std::string bytes = encodeLogEvent(ev);
  const FileLock lock(fd_);
  const std::uint64_t before = sizeOf(fd_);
  std::size_t done = 0;
  int err = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
    } else if (n < 0 && errno == EINTR) {
      continue;
    } else {
      err = n < 0 ? errno : ENOSPC;
      break;
    }
  }
  if (err != 0) {
    // never leave half an event: cut back to the whole events before this one
    const int cut = ::ftruncate(fd_, static_cast<off_t>(before));
    throw std::runtime_error("cannot append to " + path_.string() + ": " + std::strerror(err) +
                             (cut == 0 ? " (the event was not written)" : " (and the partial event could not be cut off)"));
  }
  ++next_eventnum_;
}

}  // namespace pushgrasp::messaging
