// test_cf_time.cpp -- CF time units and calendars.
#include <catch2/catch.hpp>

#include "geometry/error.h"
#include "src/io/cf_time.h"

using namespace lakecast;

TEST_CASE("CF time: civil day numbers", "[io]") {
    CHECK(daysFromCivil(1970, 1, 1) == 0);
    CHECK(daysFromCivil(2000, 3, 1) == 11017);
    CHECK(daysFromCivil(1969, 12, 31) == -1);
    for (long long n : {-800000LL, -1LL, 0LL, 59LL, 10957LL, 20000LL, 1000000LL}) {
        int y, m, d;
        calendarDate(Calendar::ProlepticGregorian, n, y, m, d);
        CHECK(daysFromCivil(y, m, d) == n);
    }
}

TEST_CASE("CF time: units and the standard calendar", "[io]") {
    const CfTimeAxis h("hours since 2020-07-01 00:00:00", "standard", "t");
    CHECK(h.secondsSince1970(0) == Approx(1593561600.0));
    CHECK(h.secondsSince1970(24) == Approx(1593648000.0));
    CHECK(h.isoLabel(36) == "2020-07-02T12:00:00Z");
    const CfTimeAxis s("seconds since 1970-01-01T00:00:00Z", "", "t");
    CHECK(s.secondsSince1970(1454414400) == Approx(1454414400.0));
    CHECK(s.isoLabel(1454414400) == "2016-02-02T12:00:00Z");
    const CfTimeAxis d("days since 2000-02-28", "gregorian", "t");
    CHECK(d.isoLabel(1) == "2000-02-29T00:00:00Z");
    CHECK(d.isoLabel(2) == "2000-03-01T00:00:00Z");
    CHECK(d.isoLabel(-0.25) == "2000-02-27T18:00:00Z");
    const CfTimeAxis m("minutes since 2001-1-1 0:0:0", "proleptic_gregorian", "t");
    CHECK(m.isoLabel(90) == "2001-01-01T01:30:00Z");
    const CfTimeAxis tz("hours since 2020-01-01 08:00:00 +08:00", "standard", "t");
    CHECK(tz.isoLabel(0) == "2020-01-01T00:00:00Z");
    const CfTimeAxis frac("seconds since 2020-01-01", "standard", "t");
    CHECK(frac.isoLabel(1.5) == "2020-01-01T00:00:01.500Z");
}

TEST_CASE("CF time: noleap, all_leap and 360_day calendars", "[io]") {
    const CfTimeAxis nl("days since 2000-01-01", "noleap", "t");
    CHECK(nl.isoLabel(59) == "2000-03-01T00:00:00Z");  // no 29 February even in 2000
    CHECK(nl.isoLabel(365) == "2001-01-01T00:00:00Z");
    CHECK(nl.isoLabel(-1) == "1999-12-31T00:00:00Z");
    const CfTimeAxis d365("days since 2000-01-01", "365_day", "t");
    CHECK(d365.isoLabel(365 * 4) == "2004-01-01T00:00:00Z");
    const CfTimeAxis al("days since 2001-02-28", "all_leap", "t");
    CHECK(al.isoLabel(1) == "2001-02-29T00:00:00Z");
    CHECK(al.isoLabel(366) == "2002-02-28T00:00:00Z");
    const CfTimeAxis d360("days since 2000-01-01", "360_day", "t");
    CHECK(d360.isoLabel(30) == "2000-02-01T00:00:00Z");
    CHECK(d360.isoLabel(59) == "2000-02-30T00:00:00Z");
    CHECK(d360.isoLabel(360) == "2001-01-01T00:00:00Z");
    CHECK(d360.isoLabel(-1) == "1999-12-30T00:00:00Z");
    // Model dates are mapped onto Gregorian seconds as written (2000-02-30 = 2000-03-01).
    CHECK(d360.secondsSince1970(59) == Approx(double(daysFromCivil(2000, 3, 1)) * 86400.0));
}

TEST_CASE("CF time: unsupported units and calendars are errors naming the variable", "[io]") {
    CHECK_THROWS_AS(CfTimeAxis("days since 2000-01-01", "julian_like", "f.nc: variable 'time'"),
                    Error);
    try {
        CfTimeAxis("days since 2000-01-01", "lunar", "f.nc: variable 'time'");
        FAIL("no error");
    } catch (const Error &e) {
        const std::string m = e.what();
        CHECK(m.find("f.nc: variable 'time'") != std::string::npos);
        CHECK(m.find("unknown calendar 'lunar'") != std::string::npos);
        CHECK(m.find("noleap") != std::string::npos);
    }
    CHECK_THROWS_AS(CfTimeAxis("days", "standard", "t"), Error);
    CHECK_THROWS_AS(CfTimeAxis("fortnights since 2000-01-01", "standard", "t"), Error);
    CHECK_THROWS_AS(CfTimeAxis("days since yesterday", "standard", "t"), Error);
    CHECK_THROWS_AS(CfTimeAxis("days since 2000-13-01", "standard", "t"), Error);
}
