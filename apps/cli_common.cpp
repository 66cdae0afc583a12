#include "cli_common.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "core/config.hpp"
#include "slam/tum_dataset.hpp"

namespace morphnav::cli {

int runGuarded(const std::function<int()>& body) {
  try {
    return body();
  } catch (const core::ConfigError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const slam::DatasetError& e) {  // a bad or unwritable TUM sequence
    std::cerr << "error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << e.what() << "\n";
    return kExitRuntimeFault;
  }
}

void printJson(const nlohmann::json& doc) {
  std::cout << doc.dump() << std::endl;
}

Table::Table(std::vector<std::string> header) {
  rows_.push_back(std::move(header));
}

void Table::row(std::vector<std::string> cells) {
  rows_.push_back(std::move(cells));
}

void Table::print(std::ostream& os) const {
  std::vector<std::size_t> width;
  for (const auto& r : rows_) {
    if (width.size() < r.size()) width.resize(r.size(), 0);
    for (std::size_t i = 0; i < r.size(); ++i)
      width[i] = std::max(width[i], r[i].size());
  }
  for (std::size_t ri = 0; ri < rows_.size(); ++ri) {
    const auto& r = rows_[ri];
    for (std::size_t i = 0; i < r.size(); ++i) {
      // First column left-aligned (labels), the rest right-aligned (numbers).
      if (i == 0) {
        os << std::left << std::setw(static_cast<int>(width[i])) << r[i];
      } else {
        os << "  " << std::right << std::setw(static_cast<int>(width[i])) << r[i];
      }
    }
    os << "\n";
    if (ri == 0) {
      std::size_t total = 0;
      for (std::size_t i = 0; i < width.size(); ++i)
        total += width[i] + (i ? 2 : 0);
      os << std::string(total, '-') << "\n";
    }
  }
}

std::vector<double> parseNumbers(const std::string& text, std::size_t n,
                                 const std::string& option) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size() || !std::isfinite(v)) {
      throw InputError(option + ": '" + item + "' is not a finite number (expected " +
                       std::to_string(n) + " comma-separated numbers, e.g. " +
                       (n == 2 ? "1.5,-2" : "1.5,-2,0") + ")");
    }
    out.push_back(v);
  }
  if (out.size() != n) {
    throw InputError(option + ": expected " + std::to_string(n) +
                     " comma-separated numbers, got '" + text + "'");
  }
  return out;
}

world::Scenario loadScenarioArg(const std::string& name_or_path) {
  try {
    return world::loadScenarioByNameOrPath(name_or_path);
  } catch (const core::ConfigError&) {
    throw;
  } catch (const std::invalid_argument& e) {
    throw InputError(name_or_path + ": " + e.what());
  } catch (const std::runtime_error& e) {  // e.g. an unreadable point-cloud file
    throw InputError(e.what());
  }
}

CLI::Validator decimalUnsigned() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        const bool digits =
            !s.empty() && s.size() <= 20 && s.find_first_not_of("0123456789") == std::string::npos;
        if (!digits || (s.size() == 20 && s > "18446744073709551615"))
          return "expected a decimal number 0..18446744073709551615, got '" + s + "'";
        return {};
      },
      "DECIMAL");
}

std::string fmt(double v, int digits) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(digits) << v;
  return os.str();
}

}  // namespace morphnav::cli
