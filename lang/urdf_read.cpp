#include "lang/urdf_read.hpp"

#include <console_bridge/console.h>

#include <exception>
#include <vector>

namespace rsc {

namespace {

/// Collects console_bridge messages (urdfdom's logging) instead of printing them.
class CaptureLog : public console_bridge::OutputHandler {
 public:
  std::vector<std::string> errors;
  void log(const std::string& text, console_bridge::LogLevel level, const char* /*file*/, int /*line*/) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) errors.push_back(text);
  }
};

}  // namespace

urdf::ModelInterfaceSharedPtr parse_urdf_quietly(const std::string& path, std::string& error) {
  CaptureLog capture;
  console_bridge::OutputHandler* previous = console_bridge::getOutputHandler();
  console_bridge::useOutputHandler(&capture);
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDFFile(path);
  } catch (const std::exception& e) {
    capture.errors.emplace_back(e.what());
    model.reset();
  }
  console_bridge::useOutputHandler(previous);
  error = capture.errors.empty() ? std::string() : capture.errors.front();
  return model;
}

}  // namespace rsc
