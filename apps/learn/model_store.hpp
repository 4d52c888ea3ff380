#pragma once
// Where pushgrasp-learn reads and writes model files: the messaging library's .pgmodel files
// (one transition_model_t in an LCM event log, written atomically).

#include "pushgrasp/messaging/files.hpp"

namespace pushgrasp::learn {
namespace store = messaging;
}  // namespace pushgrasp::learn
