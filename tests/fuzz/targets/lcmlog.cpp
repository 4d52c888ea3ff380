// The checked file layer on LCM logs: messaging::LogReader with resynchronization (experience
// files, run logs) and strict reading (message files), over bytes as a file on disk. Every
// claimed length is checked against the file; nothing may allocate more than the file holds.
// Then messaging::LogAppender (the executor's experience file) appends one event to the same
// bytes: on a log without damage, it must read back as the whole events before plus this one.
#include "../fuzz_common.hpp"

#include "pushgrasp/messaging/files.hpp"
#include "pushgrasp/messaging/log_file.hpp"

#include <stdexcept>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace pg = pushgrasp;
  static pg::fuzz::ScratchCleanup cleanup{".lcmlog"};
  const auto& f = pg::fuzz::writeScratch(data, size, ".lcmlog");
  try {
    pg::messaging::LogReader r(f);
    pg::messaging::LogEvent ev;
    std::size_t bytes = 0;
    while (r.next(ev) == pg::messaging::LogReader::Next::Event) {
      bytes += ev.data.size() + ev.channel.size();
      if (bytes > size) std::abort();  // more than the file holds
    }
    if (r.skippedBytes() > size) std::abort();
  } catch (const std::exception&) {
  }
  try {
    (void)pg::messaging::readMessageFile(f);
  } catch (const std::exception&) {
  }
  try {
    int before = 0, damaged = 0;
    pg::messaging::LogEvent mine;
    mine.timestamp = 42;
    mine.channel = "PUSHGRASP_ACTION_OUTCOME";
    mine.data = "outcome";
    {
      pg::messaging::LogAppender a(f);
      before = a.eventsAtOpen();
      damaged = a.damagedAtOpen();
      a.append(mine);
    }
    pg::messaging::LogReader r(f);
    pg::messaging::LogEvent ev;
    int n = 0;
    while (r.next(ev) == pg::messaging::LogReader::Next::Event) ++n;
    if (r.truncated()) std::abort();  // the appender left a cut-short tail
    if (damaged == 0 && (n != before + 1 || r.damaged() != 0 || ev.data != mine.data || ev.eventnum != before))
      std::abort();
  } catch (const std::invalid_argument&) {  // not a log: refused, the file untouched
  }
  return 0;
}
