#include "util/utc_time.hpp"

#include <cctype>
#include <string_view>

#include "rfm/util/error.hpp"
#include "rfm/util/number_text.hpp"
#include "rfm/util/text.hpp"

namespace rfm {

namespace {

// Days from 1970-01-01 of a proleptic Gregorian date (H. Hinnant's algorithm).
std::int64_t days_from_civil(std::int64_t y, unsigned m, unsigned d) {
  y -= m <= 2;
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const unsigned yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<std::int64_t>(doe) - 719468;
}

}  // namespace

UtcTime parse_utc_time(const std::string& text_in, const ErrorLocation& where) {
  const std::string text = trim(text_in);
  auto bad = [&]() {
    return Error(ErrorKind::InvalidContent, where,
                 "expected a UTC time YYYY-MM-DDTHH:MM:SS.ffffffZ, found '" + text_in + "'");
  };
  if (text.size() < 19) throw bad();
  auto digits = [&](std::size_t pos, std::size_t n) {
    int v = 0;
    for (std::size_t i = pos; i < pos + n; ++i) {
      if (!std::isdigit(static_cast<unsigned char>(text[i]))) throw bad();
      v = v * 10 + (text[i] - '0');
    }
    return v;
  };
  if (text[4] != '-' || text[7] != '-' || (text[10] != 'T' && text[10] != ' ') || text[13] != ':' ||
      text[16] != ':')
    throw bad();
  const int year = digits(0, 4), month = digits(5, 2), day = digits(8, 2);
  const int hour = digits(11, 2), minute = digits(14, 2), second = digits(17, 2);
  if (month < 1 || month > 12 || day < 1 || day > 31 || hour > 23 || minute > 59 || second > 60)
    throw bad();
  double fraction = 0.0;
  std::size_t i = 19;
  if (i < text.size() && text[i] == '.') {
    const std::size_t point = i++;
    while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) ++i;
    if (i == point + 1) throw bad();
    // ".ffffff" read correctly rounded, not summed digit by digit.
    fraction = *parse_double(std::string_view(text).substr(point, i - point));
  }
  if (i < text.size() && text[i] == 'Z') ++i;
  if (i != text.size()) throw bad();
  UtcTime t;
  t.seconds = (days_from_civil(year, static_cast<unsigned>(month), static_cast<unsigned>(day)) -
               days_from_civil(2000, 1, 1)) *
                  86400 +
              hour * 3600 + minute * 60 + second;
  t.fraction = fraction;
  return t;
}

double seconds_between(const UtcTime& a, const UtcTime& b) {
  return static_cast<double>(b.seconds - a.seconds) + (b.fraction - a.fraction);
}

}  // namespace rfm
