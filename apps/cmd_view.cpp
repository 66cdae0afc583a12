// `morphnav view RUN_DIR [--port N]`: serves a run directory (its report.html, log.mcap, ...)
// on 127.0.0.1 and prints the URL; Ctrl-C stops it.
// `morphnav log-info LOG.mcap [--json]`: what a log holds, read by our checking reader; a
// truncated or corrupted file is named with the byte offset of the defect (exit 2).

#include <csignal>
#include <filesystem>
#include <iostream>

#include "bridge/http_file_server.hpp"
#include "bridge/mcap_reader.hpp"
#include "cli_common.hpp"
#include "commands.hpp"

namespace morphnav::cli {

namespace {
std::atomic<bool> g_stop{false};
extern "C" void onStopSignal(int) {
  g_stop = true;
}
}  // namespace

void registerViewCommand(CLI::App& app, int& exit_code) {
  auto dir = std::make_shared<std::string>();
  auto port = std::make_shared<int>(0);
  auto* cmd = app.add_subcommand("view", "serve a run directory's report.html on 127.0.0.1");
  cmd->add_option("run_dir", *dir, "a run directory (sim/demo --out)")->required();
  cmd->add_option("--port", *port, "TCP port on 127.0.0.1 (0: a free one)")->capture_default_str();
  cmd->callback([dir, port, &exit_code] {
    exit_code = runGuarded([&] {
      const std::filesystem::path root(*dir);
      std::error_code ec;
      if (!std::filesystem::is_directory(root, ec))
        throw InputError(*dir + ": not a directory (give a run directory: sim/demo --out DIR)");
      if (!std::filesystem::is_regular_file(root / "report.html", ec))
        throw InputError(*dir + ": no report.html in it (written by sim/demo --out)");
      if (*port < 0 || *port > 65535) throw InputError("--port: expected 0..65535");
      bridge::HttpFileServer server(root, static_cast<std::uint16_t>(*port));
      std::signal(SIGINT, onStopSignal);
      std::signal(SIGTERM, onStopSignal);
      std::cout << "http://127.0.0.1:" << server.port() << "/report.html" << std::endl;
      std::cerr << "serving " << std::filesystem::canonical(root).string()
                << " on 127.0.0.1 only; Ctrl-C stops\n";
      server.serve(g_stop);
      std::cerr << "stopped after " << server.requestsServed() << " requests\n";
      return kExitOk;
    });
  });
}

void registerLogInfoCommand(CLI::App& app, int& exit_code) {
  auto file = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  auto* cmd = app.add_subcommand("log-info", "what a log.mcap holds; names a defect's offset");
  cmd->add_option("file", *file, "an MCAP file")->required();
  cmd->add_flag("--json", *json, "one JSON document on stdout");
  cmd->callback([file, json, &exit_code] {
    exit_code = runGuarded([&] {
      const bridge::McapReadResult r = bridge::readMcapFile(*file);
      if (*json) {
        nlohmann::json topics = nlohmann::json::object();
        for (const auto& [id, ch] : r.channels)
          topics[ch.topic] = {
              {"schema", r.schemas.count(ch.schema_id) ? r.schemas.at(ch.schema_id) : ""},
              {"messages", r.message_counts.count(id) ? r.message_counts.at(id) : 0}};
        printJson({{"ok", r.ok},
                   {"error", r.error},
                   {"footer", r.footer},
                   {"schemas", r.schemas.size()},
                   {"channels", r.channels.size()},
                   {"messages", r.messages},
                   {"chunks", r.chunks},
                   {"topics", topics}});
      } else {
        Table t({"topic", "schema", "messages"});
        for (const auto& [id, ch] : r.channels)
          t.row({ch.topic, r.schemas.count(ch.schema_id) ? r.schemas.at(ch.schema_id) : "-",
                 std::to_string(r.message_counts.count(id) ? r.message_counts.at(id) : 0)});
        t.print(std::cout);
        std::cout << r.messages << " messages in " << r.chunks << " chunks"
                  << (r.footer ? ", summary and footer present" : "") << "\n";
      }
      if (!r.ok) {
        std::cerr << "morphnav: " << r.error << "\n";
        return kExitBadInput;
      }
      return kExitOk;
    });
  });
}

}  // namespace morphnav::cli
