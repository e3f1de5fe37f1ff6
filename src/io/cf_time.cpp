// cf_time.cpp -- CF time decoding (units "<unit> since <date>", calendars).
#include "src/io/cf_time.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "geometry/error.h"

namespace lakecast {
namespace {

std::string lower(std::string s) {
    for (char &c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

std::string trim(const std::string &s) {
    const auto b = s.find_first_not_of(" \t\r\n");
    if (b == std::string::npos) return {};
    const auto e = s.find_last_not_of(" \t\r\n");
    return s.substr(b, e - b + 1);
}

long long floorDiv(long long a, long long b) {
    return a / b - ((a % b != 0) && ((a < 0) != (b < 0)));
}

// Cumulative days before each month (non-leap / leap).
constexpr int kCum[2][13] = {{0, 31, 59, 90, 120, 151, 181, 212, 243, 273, 304, 334, 365},
                             {0, 31, 60, 91, 121, 152, 182, 213, 244, 274, 305, 335, 366}};

}  // namespace

long long daysFromCivil(int year, int month, int day) {
    long long y = year - (month <= 2 ? 1 : 0);
    const long long era = floorDiv(y, 400);
    const long long yoe = y - era * 400;
    const long long mp = (month + 9) % 12;
    const long long doy = (153 * mp + 2) / 5 + day - 1;
    const long long doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    return era * 146097 + doe - 719468;
}

static void civilFromDays(long long z, int &year, int &month, int &day) {
    z += 719468;
    const long long era = floorDiv(z, 146097);
    const long long doe = z - era * 146097;
    const long long yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
    const long long doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    const long long mp = (5 * doy + 2) / 153;
    day = int(doy - (153 * mp + 2) / 5 + 1);
    month = int(mp < 10 ? mp + 3 : mp - 9);
    year = int(yoe + era * 400 + (month <= 2 ? 1 : 0));
}

Calendar parseCalendar(const std::string &name, const std::string &what) {
    const std::string c = lower(trim(name));
    if (c.empty() || c == "standard" || c == "gregorian") return Calendar::Standard;
    if (c == "proleptic_gregorian") return Calendar::ProlepticGregorian;
    if (c == "noleap" || c == "365_day") return Calendar::NoLeap;
    if (c == "all_leap" || c == "366_day") return Calendar::AllLeap;
    if (c == "360_day") return Calendar::Day360;
    throw Error(what + ": unknown calendar '" + name +
                "' (expected standard, gregorian, proleptic_gregorian, noleap, 365_day, "
                "all_leap, 366_day or 360_day)");
}

long long calendarDayNumber(Calendar c, int year, int month, int day) {
    switch (c) {
        case Calendar::Standard:
        case Calendar::ProlepticGregorian:
            return daysFromCivil(year, month, day);
        case Calendar::NoLeap:
            return (long long)year * 365 + kCum[0][month - 1] + day - 1;
        case Calendar::AllLeap:
            return (long long)year * 366 + kCum[1][month - 1] + day - 1;
        case Calendar::Day360:
            return (long long)year * 360 + (month - 1) * 30 + day - 1;
    }
    return 0;
}

void calendarDate(Calendar c, long long n, int &year, int &month, int &day) {
    if (c == Calendar::Standard || c == Calendar::ProlepticGregorian) {
        civilFromDays(n, year, month, day);
        return;
    }
    if (c == Calendar::Day360) {
        year = int(floorDiv(n, 360));
        const long long r = n - (long long)year * 360;
        month = int(r / 30) + 1;
        day = int(r % 30) + 1;
        return;
    }
    const int len = c == Calendar::NoLeap ? 365 : 366;
    const int *cum = kCum[c == Calendar::NoLeap ? 0 : 1];
    year = int(floorDiv(n, len));
    const int r = int(n - (long long)year * len);
    month = 1;
    while (month < 12 && r >= cum[month]) ++month;
    day = r - cum[month - 1] + 1;
}

std::string formatIso(const CalendarDateTime &d) {
    char buf[64];
    const double s = d.second;
    const int whole = int(std::floor(s));
    const double frac = s - whole;
    if (frac > 1e-6)
        std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%06.3fZ", d.year, d.month, d.day,
                      d.hour, d.minute, s);
    else
        std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02dZ", d.year, d.month, d.day,
                      d.hour, d.minute, whole);
    return buf;
}

CfTimeAxis::CfTimeAxis(const std::string &units, const std::string &calendar,
                       const std::string &what) {
    m_calendar = parseCalendar(calendar, what);
    const std::string u = lower(trim(units));
    const auto pos = u.find(" since ");
    if (pos == std::string::npos)
        throw Error(what + ": time units '" + units +
                    "' are not of the form '<unit> since <date>'");
    const std::string unit = trim(u.substr(0, pos));
    if (unit == "s" || unit == "sec" || unit == "secs" || unit == "second" || unit == "seconds")
        m_unitSeconds = 1.0;
    else if (unit == "min" || unit == "mins" || unit == "minute" || unit == "minutes")
        m_unitSeconds = 60.0;
    else if (unit == "h" || unit == "hr" || unit == "hrs" || unit == "hour" || unit == "hours")
        m_unitSeconds = 3600.0;
    else if (unit == "d" || unit == "day" || unit == "days")
        m_unitSeconds = 86400.0;
    else if (unit == "ms" || unit == "millisecond" || unit == "milliseconds")
        m_unitSeconds = 1e-3;
    else if (unit == "month" || unit == "months" || unit == "mon" || unit == "mons")
        m_unitMonths = 1;
    else if (unit == "year" || unit == "years" || unit == "yr" || unit == "yrs")
        m_unitMonths = 12;
    else
        throw Error(what + ": unsupported time unit '" + unit + "' in '" + units +
                    "' (expected seconds, minutes, hours, days, months or years)");
    if (m_unitMonths > 0) {
        // 360_day: exact. Otherwise the mean (for unitSeconds() only; dates count months).
        m_unitSeconds =
            m_unitMonths * 86400.0 * (m_calendar == Calendar::Day360 ? 30.0 : 30.436875);
        if (m_calendar == Calendar::Day360) m_unitMonths = 0;
    }

    // Reference date: YYYY-M-D[(T| )hh[:mm[:ss[.fff]]]][Z| UTC| +hh[:mm]| -hh[:mm]]
    std::string ref = trim(units.substr(pos + 7));
    int y = 0, mo = 1, d = 1, hh = 0, mi = 0;
    double ss = 0.0;
    const char *p = ref.c_str();
    char *end = nullptr;
    bool ok = true;
    const bool neg = *p == '-';
    if (neg) ++p;
    y = int(std::strtol(p, &end, 10));
    if (end == p) ok = false;
    if (neg) y = -y;
    p = end;
    if (ok && *p == '-') {
        mo = int(std::strtol(p + 1, &end, 10));
        p = end;
        if (*p == '-') {
            d = int(std::strtol(p + 1, &end, 10));
            p = end;
        }
    }
    while (*p == ' ' || *p == 'T' || *p == 't') ++p;
    if (ok && std::isdigit(static_cast<unsigned char>(*p))) {
        hh = int(std::strtol(p, &end, 10));
        p = end;
        if (*p == ':') {
            mi = int(std::strtol(p + 1, &end, 10));
            p = end;
            if (*p == ':') {
                ss = std::strtod(p + 1, &end);
                p = end;
            }
        }
    }
    while (*p == ' ') ++p;
    double tzSeconds = 0.0;
    std::string rest = lower(p);
    if (rest == "z" || rest == "utc" || rest == "gmt" || rest.empty()) {
    } else if (rest[0] == '+' || rest[0] == '-') {
        const int sign = rest[0] == '-' ? -1 : 1;
        int th = 0, tm = 0;
        const std::string tz = rest.substr(1);
        if (tz.find(':') != std::string::npos)
            std::sscanf(tz.c_str(), "%d:%d", &th, &tm);
        else if (tz.size() == 4)
            std::sscanf(tz.c_str(), "%2d%2d", &th, &tm);
        else
            th = std::atoi(tz.c_str());
        tzSeconds = sign * (th * 3600.0 + tm * 60.0);
    } else {
        ok = false;
    }
    const int monthDays = m_calendar == Calendar::Day360 ? 30 : 31;
    if (!ok || mo < 1 || mo > 12 || d < 1 || d > monthDays || hh < 0 || hh > 24 || mi < 0 ||
        mi > 59 || ss < 0 || ss >= 61)
        throw Error(what + ": cannot read the reference date in time units '" + units + "'");
    m_refDay = calendarDayNumber(m_calendar, y, mo, d);
    m_refSecond = hh * 3600.0 + mi * 60.0 + ss - tzSeconds;
}

namespace {

/// Days in month (year, month) of calendar c.
long long monthLength(Calendar c, int year, int month) {
    const int ny = month == 12 ? year + 1 : year, nm = month == 12 ? 1 : month + 1;
    return calendarDayNumber(c, ny, nm, 1) - calendarDayNumber(c, year, month, 1);
}

}  // namespace

CalendarDateTime CfTimeAxis::dateOf(double value) const {
    long long baseDay = m_refDay;
    double total = m_refSecond + value * m_unitSeconds;
    if (m_unitMonths > 0) {
        // Calendar months: whole months from the reference date, then a fraction of the next.
        const double months = value * m_unitMonths;
        const double whole = std::floor(months + 1e-9);
        int y, mo, d;
        calendarDate(m_calendar, m_refDay, y, mo, d);
        const long long idx = (long long)y * 12 + (mo - 1) + (long long)whole;
        y = int(floorDiv(idx, 12));
        mo = int(idx - (long long)y * 12) + 1;
        const long long len = monthLength(m_calendar, y, mo);
        baseDay = calendarDayNumber(m_calendar, y, mo, int(std::min<long long>(d, len)));
        total = m_refSecond + std::max(0.0, months - whole) * double(len) * 86400.0;
    }
    // Split into whole days and seconds within the day, rounding to the millisecond.
    const double ms = std::round(total * 1000.0);
    const long long msl = (long long)ms;
    const long long dayMs = 86400000LL;
    const long long dayOff = floorDiv(msl, dayMs);
    const long long inDay = msl - dayOff * dayMs;
    CalendarDateTime r;
    calendarDate(m_calendar, baseDay + dayOff, r.year, r.month, r.day);
    r.hour = int(inDay / 3600000);
    r.minute = int((inDay / 60000) % 60);
    r.second = double(inDay % 60000) / 1000.0;
    return r;
}

double CfTimeAxis::secondsSince1970(double value) const {
    const CalendarDateTime d = dateOf(value);
    return double(daysFromCivil(d.year, d.month, d.day)) * 86400.0 + d.hour * 3600.0 +
           d.minute * 60.0 + d.second;
}

std::string CfTimeAxis::isoLabel(double value) const { return formatIso(dateOf(value)); }

}  // namespace lakecast
