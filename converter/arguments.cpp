#include "arguments.hpp"

#include "rfm/util/number_text.hpp"

namespace rfm::cli {

namespace {
bool matches(const std::string& arg, std::initializer_list<const char*> names) {
  for (const char* n : names)
    if (arg == n) return true;
  return false;
}
bool looks_like_number(const std::string& s) {
  return rfm::parse_double(s).has_value();
}
}  // namespace

double parse_number(const std::string& text, const std::string& what) {
  const std::optional<double> v = rfm::parse_double(text);
  if (!v) throw UsageError(what + " expects a finite number, got '" + text + "'");
  return *v;
}

bool Arguments::flag(std::initializer_list<const char*> names) {
  bool found = false;
  for (auto it = args_.begin(); it != args_.end();) {
    if (matches(*it, names)) {
      found = true;
      it = args_.erase(it);
    } else {
      ++it;
    }
  }
  return found;
}

std::optional<std::string> Arguments::value(std::initializer_list<const char*> names) {
  std::vector<std::string> all = values(names);
  if (all.empty()) return std::nullopt;
  if (all.size() > 1) throw UsageError(std::string(*names.begin()) + " given more than once");
  return all.front();
}

std::vector<std::string> Arguments::values(std::initializer_list<const char*> names) {
  std::vector<std::string> out;
  for (auto it = args_.begin(); it != args_.end();) {
    if (matches(*it, names)) {
      if (it + 1 == args_.end()) throw UsageError(*it + " expects a value");
      out.push_back(*(it + 1));
      it = args_.erase(it, it + 2);
    } else {
      ++it;
    }
  }
  return out;
}

std::optional<double> Arguments::number(std::initializer_list<const char*> names) {
  const std::optional<std::string> v = value(names);
  if (!v) return std::nullopt;
  return parse_number(*v, *names.begin());
}

std::vector<std::string> Arguments::positionals() {
  for (const std::string& a : args_)
    if (a.size() > 1 && a[0] == '-' && !looks_like_number(a))
      throw UsageError("unknown option '" + a + "'");
  return args_;
}

}  // namespace rfm::cli
