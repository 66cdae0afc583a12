// The report page bundle (web/report/dist: report.js and report.css), compiled into the binary
// with the assembler's .incbin so that `morphnav` writes report.html with no files at run time.
// MORPHNAV_REPORT_JS / MORPHNAV_REPORT_CSS are set by src/bridge/CMakeLists.txt when the
// bundle is built; without them the page is absent (htmlReportAvailable() is false).

#include <string_view>

#if defined(MORPHNAV_REPORT_JS) && defined(MORPHNAV_REPORT_CSS)
#define MORPHNAV_INCBIN(sym, file)                                                                 \
  __asm__(".section .rodata\n.balign 16\n.global " #sym "_begin\n" #sym "_begin:\n.incbin \"" file \
          "\"\n.global " #sym "_end\n" #sym "_end:\n.byte 0\n.previous\n")
MORPHNAV_INCBIN(morphnav_report_js, MORPHNAV_REPORT_JS);
MORPHNAV_INCBIN(morphnav_report_css, MORPHNAV_REPORT_CSS);
extern "C" const char morphnav_report_js_begin[], morphnav_report_js_end[];
extern "C" const char morphnav_report_css_begin[], morphnav_report_css_end[];
#endif

namespace morphnav::bridge {

std::string_view reportScript() {
#if defined(MORPHNAV_REPORT_JS) && defined(MORPHNAV_REPORT_CSS)
  return {morphnav_report_js_begin,
          static_cast<std::size_t>(morphnav_report_js_end - morphnav_report_js_begin)};
#else
  return {};
#endif
}

std::string_view reportStyle() {
#if defined(MORPHNAV_REPORT_JS) && defined(MORPHNAV_REPORT_CSS)
  return {morphnav_report_css_begin,
          static_cast<std::size_t>(morphnav_report_css_end - morphnav_report_css_begin)};
#else
  return {};
#endif
}

}  // namespace morphnav::bridge
