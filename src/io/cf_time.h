// cf_time.h -- CF time coordinates: "<unit> since <date>" in the CF calendars.
#pragma once

#include <string>

namespace lakecast {

enum class Calendar { Standard, ProlepticGregorian, NoLeap, AllLeap, Day360 };

/// A calendar date-time in some calendar (fields as written, seconds may be fractional).
struct CalendarDateTime {
    int year = 1970, month = 1, day = 1, hour = 0, minute = 0;
    double second = 0.0;
};

/// A parsed CF time `units` + `calendar` pair.
class CfTimeAxis {
  public:
    /// Throws lakecast::Error naming `what` (e.g. "file.nc: variable 'time'") for units that
    /// are not "<unit> since <date>" or a calendar that is not supported. "months since" and
    /// "years since" count calendar months / years (whole units land on the reference day of
    /// the month, clamped to the month's length; a fraction is that part of the month or
    /// year); in the 360_day calendar a month is exactly 30 days, a year 360.
    CfTimeAxis(const std::string &units, const std::string &calendar, const std::string &what);

    /// Calendar date of a coordinate value, in the file's calendar.
    CalendarDateTime dateOf(double value) const;
    /// Seconds since 1970-01-01T00:00:00Z. For non-Gregorian calendars the model calendar's
    /// date is read as if it were a proleptic Gregorian date (360_day's Feb 30 = 2 Mar).
    double secondsSince1970(double value) const;
    /// ISO 8601 in the file's calendar, e.g. "2020-07-01T06:00:00Z".
    std::string isoLabel(double value) const;

    Calendar calendar() const { return m_calendar; }
    double unitSeconds() const { return m_unitSeconds; }

  private:
    Calendar m_calendar = Calendar::Standard;
    double m_unitSeconds = 1.0;
    int m_unitMonths = 0;      // "months"/"years" since: calendar months per unit (0 = fixed)
    long long m_refDay = 0;    // reference date as a day number in m_calendar
    double m_refSecond = 0.0;  // seconds into that day (timezone applied)
};

Calendar parseCalendar(const std::string &name, const std::string &what);
/// Day number (days since 0000-03-01-ish epoch internal to the calendar) and back.
long long calendarDayNumber(Calendar c, int year, int month, int day);
void calendarDate(Calendar c, long long dayNumber, int &year, int &month, int &day);
/// Days since 1970-01-01 of a proleptic Gregorian date (Howard Hinnant's algorithm).
long long daysFromCivil(int year, int month, int day);
std::string formatIso(const CalendarDateTime &d);

}  // namespace lakecast
