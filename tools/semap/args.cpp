#include "semap/args.hpp"

#include <charconv>
#include <sstream>

namespace semap::cli {

Args::Args(std::string command, std::string usage, std::span<const std::string> argv)
    : command_(std::move(command)), usage_(std::move(usage)) {
  for (std::size_t i = 0; i < argv.size(); ++i) {
    const std::string& a = argv[i];
    if (a == "--help" || a == "-h") {
      help_ = true;
    } else if (a.rfind("--", 0) == 0 && a.size() > 2) {
      const auto eq = a.find('=');
      if (eq != std::string::npos) {
        options_.emplace_back(a.substr(2, eq - 2), a.substr(eq + 1));
      } else if (i + 1 < argv.size() && argv[i + 1].rfind("--", 0) != 0) {
        options_.emplace_back(a.substr(2), argv[i + 1]);  // a flag reads it back if it has no value
        ++i;
      } else {
        options_.emplace_back(a.substr(2), std::nullopt);
      }
    } else {
      positionals_.push_back(a);
    }
  }
  used_.assign(options_.size(), false);
}

std::optional<std::string> Args::take(const std::string& name) {
  std::optional<std::string> value;
  bool found = false;
  for (std::size_t i = 0; i < options_.size(); ++i)
    if (options_[i].first == name) {
      used_[i] = true;
      found = true;
      value = options_[i].second;
    }
  if (found && !value) throw UsageError(command_ + ": --" + name + " needs a value");
  return value;
}

std::string Args::text(const std::string& name, const std::string& fallback, const std::string& help) {
  declared_.push_back({name, help, fallback});
  return take(name).value_or(fallback);
}

std::optional<std::string> Args::optional_text(const std::string& name, const std::string& help) {
  declared_.push_back({name, help, ""});
  return take(name);
}

long Args::integer(const std::string& name, long fallback, const std::string& help, long min, long max) {
  declared_.push_back({name, help, std::to_string(fallback)});
  const auto v = take(name);
  if (!v) return fallback;
  long out = 0;
  const auto [end, ec] = std::from_chars(v->data(), v->data() + v->size(), out);
  if (ec != std::errc() || end != v->data() + v->size())
    throw UsageError(command_ + ": --" + name + " expects an integer, got '" + *v + "'");
  if (out < min || out > max)
    throw UsageError(command_ + ": --" + name + "=" + *v + " is outside [" + std::to_string(min) + ", " +
                     std::to_string(max) + "]");
  return out;
}

double Args::real(const std::string& name, double fallback, const std::string& help, double min, double max) {
  std::ostringstream f;
  f << fallback;
  declared_.push_back({name, help, f.str()});
  const auto v = take(name);
  if (!v) return fallback;
  double out = 0;
  std::size_t used = 0;
  try {
    out = std::stod(*v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != v->size() || v->empty())
    throw UsageError(command_ + ": --" + name + " expects a number, got '" + *v + "'");
  if (!(out >= min && out <= max))
    throw UsageError(command_ + ": --" + name + "=" + *v + " is outside [" + std::to_string(min) + ", " +
                     std::to_string(max) + "]");
  return out;
}

bool Args::flag(const std::string& name, const std::string& help) {
  declared_.push_back({name, help, "", true});
  bool found = false;
  for (std::size_t i = 0; i < options_.size(); ++i)
    if (options_[i].first == name) {
      used_[i] = true;
      found = true;
      // "--flag value" was split greedily: give the value back as a positional.
      if (options_[i].second) {
        positionals_.insert(positionals_.begin() + static_cast<std::ptrdiff_t>(positional_used_), *options_[i].second);
        options_[i].second.reset();
      }
    }
  return found;
}

std::optional<std::string> Args::positional(const std::string& name, const std::string& help, bool required) {
  declared_.push_back({name, help, "", false, true});
  if (positional_used_ < positionals_.size()) return positionals_[positional_used_++];
  if (required && !help_) throw UsageError(command_ + ": missing " + name + " (see semap " + command_ + " --help)");
  return std::nullopt;
}

std::string Args::help() const {
  std::ostringstream out;
  out << "usage: semap " << command_ << " " << usage_ << "\n";
  for (const auto& d : declared_) {
    out << "  " << (d.is_positional ? d.name : "--" + d.name + (d.is_flag ? "" : " VALUE"));
    out << "\n      " << d.help;
    if (!d.is_flag && !d.is_positional && !d.fallback.empty()) out << " (default: " << d.fallback << ")";
    out << "\n";
  }
  return out.str();
}

void Args::finish() const {
  for (std::size_t i = 0; i < options_.size(); ++i)
    if (!used_[i]) throw UsageError(command_ + ": unknown option --" + options_[i].first + " (see semap " + command_ + " --help)");
  if (positional_used_ < positionals_.size())
    throw UsageError(command_ + ": unexpected argument '" + positionals_[positional_used_] + "'");
}

}  // namespace semap::cli
