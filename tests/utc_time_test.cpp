// UTC time stamps of sensor metadata (utc_time.hpp): exact differences,
// calendar arithmetic across leap days, the accepted spellings and errors.
#include "util/utc_time.hpp"

#include <gtest/gtest.h>

#include <string>

#include "rfm/util/error.hpp"

namespace rfm {
namespace {

TEST(UtcTime, DifferencesAreExactToTheMicrosecond) {
  const UtcTime a = parse_utc_time("2017-05-25T13:37:33.982103Z", "t");
  const UtcTime b = parse_utc_time("2017-05-25T13:37:39.990313Z", "t");
  EXPECT_NEAR(seconds_between(a, b), 6.00821, 1e-12);
  // 2016 is a leap year: 2016-02-28 to 2016-03-01 is two days.
  EXPECT_DOUBLE_EQ(seconds_between(parse_utc_time("2016-02-28T00:00:00", "t"),
                                   parse_utc_time("2016-03-01 00:00:00Z", "t")),
                   2 * 86400.0);
  // 2000-01-01T00:00:00 is second 0; 2018-12-26T10:48:55.449Z as SPOT/PHR write it.
  EXPECT_EQ(parse_utc_time("2000-01-01T00:00:00Z", "t").seconds, 0);
  const UtcTime c = parse_utc_time("2018-12-26T10:48:55.4490000Z", "t");
  EXPECT_EQ(c.seconds % 86400, 10 * 3600 + 48 * 60 + 55);
  EXPECT_NEAR(c.fraction, 0.449, 1e-12);
}

// The fraction is read by the one number reader, correctly rounded: summing
// digit * 0.1^k gave 0.30000000000000004 for ".3".
TEST(UtcTime, FractionIsTheNearestDouble) {
  EXPECT_EQ(parse_utc_time("2017-05-25T13:37:33.3Z", "t").fraction, 0.3);
  EXPECT_EQ(parse_utc_time("2017-05-25T13:37:33.982103Z", "t").fraction, 0.982103);
  EXPECT_EQ(parse_utc_time("  2017-05-25T13:37:33.123456789 ", "t").fraction, 0.123456789);
  EXPECT_EQ(parse_utc_time("2017-05-25T13:37:33Z", "t").fraction, 0.0);
}

TEST(UtcTime, BadTextNamesWhereAndWhat) {
  try {
    parse_utc_time("2017-13-25T13:37:39Z", "f.xml, element IMD.IMAGE.TLCTIME");
    FAIL() << "month 13 accepted";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "f.xml, element IMD.IMAGE.TLCTIME: expected a UTC time YYYY-MM-DDTHH:MM:SS.ffffffZ, "
              "found '2017-13-25T13:37:39Z'");
  }
  EXPECT_THROW(parse_utc_time("2017-05-25T13:37:39.Z", "t"), Error);
  EXPECT_THROW(parse_utc_time("2017-05-25T13:37:39Zx", "t"), Error);
  EXPECT_THROW(parse_utc_time("yesterday", "t"), Error);
}

}  // namespace
}  // namespace rfm
