#include "cablelash/identify/solver_messages.hpp"

#include <mutex>

#include <glog/logging.h>

namespace cablelash {

namespace {

std::mutex g_mutex;
std::vector<std::string> g_messages;

class KeepingSink final : public google::LogSink {
 public:
  void send(google::LogSeverity severity, const char* /*full_filename*/, const char* /*base_filename*/,
            int /*line*/, const google::LogMessageTime& /*time*/, const char* message, std::size_t length) override {
    if (severity < google::GLOG_WARNING) return;
    const std::lock_guard<std::mutex> lock(g_mutex);
    g_messages.push_back("ceres: " + std::string(message, length));
  }
};

}  // namespace

void route_solver_messages() {
  static KeepingSink sink;
  static std::once_flag once;
  std::call_once(once, [] {
    FLAGS_logtostderr = false;
    FLAGS_alsologtostderr = false;
    FLAGS_stderrthreshold = google::GLOG_FATAL;  // a FATAL aborts anyway: let it say why
    FLAGS_minloglevel = google::GLOG_WARNING;
    for (const google::LogSeverity s : {google::GLOG_INFO, google::GLOG_WARNING, google::GLOG_ERROR})
      google::SetLogDestination(s, "");  // "" = no log file
    if (!google::IsGoogleLoggingInitialized()) google::InitGoogleLogging("cablelash");
    google::AddLogSink(&sink);
  });
}

std::vector<std::string> take_solver_messages() {
  const std::lock_guard<std::mutex> lock(g_mutex);
  std::vector<std::string> out;
  out.swap(g_messages);
  return out;
}

}  // namespace cablelash
