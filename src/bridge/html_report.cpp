#include "bridge/html_report.hpp"

#include <fstream>
#include <stdexcept>
#include <string_view>

namespace morphnav::bridge {

// report_assets.cpp: the bundle built from web/report at build time (empty without one).
std::string_view reportScript();
std::string_view reportStyle();

bool htmlReportAvailable() {
  return !reportScript().empty();
}

std::string htmlReportUnavailableReason() {
  return "this morphnav was built without the report page (Node.js and web/report/node_modules "
         "are needed at configure time: run scripts/bootstrap.sh)";
}

namespace {
std::string escapeHtml(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '&':
        o += "&amp;";
        break;
      default:
        o += c;
    }
  }
  return o;
}
}  // namespace

std::string htmlReport(const std::string& title, const nlohmann::json& data) {
  // JSON may hold "</script>" in a string (a scenario name): "<\/" is the same JSON string.
  std::string json = data.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::string safe;
  safe.reserve(json.size());
  for (std::size_t i = 0; i < json.size(); ++i) {
    if (json[i] == '<' && i + 1 < json.size() && json[i + 1] == '/') {
      safe += "<\\/";
      ++i;
    } else {
      safe += json[i];
    }
  }
  std::string page;
  page.reserve(safe.size() + reportScript().size() + reportStyle().size() + 512);
  page += "<!doctype html><html><head><meta charset=\"utf-8\"><title>";
  page += escapeHtml(title);
  page += "</title><style>";
  page += reportStyle();
  page += "</style></head><body><div id=\"app\"></div><script>window.MORPHNAV_REPORT = ";
  page += safe;
  page += ";</script><script>";
  page += reportScript();
  page += "</script></body></html>";
  return page;
}

bool writeHtmlReport(const std::filesystem::path& path, const std::string& title,
                     const nlohmann::json& data) {
  if (!htmlReportAvailable()) return false;
  std::ofstream f(path, std::ios::binary);
  f << htmlReport(title, data);
  if (!f) throw std::runtime_error("cannot write " + path.string());
  return true;
}

}  // namespace morphnav::bridge
