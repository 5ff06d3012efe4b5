#include "hemirad/settings.h"

#include <cmath>
#include <sstream>

namespace hemirad {
namespace {

bool whole(SettingKind k) {
  return k == SettingKind::Integer || k == SettingKind::Boolean || k == SettingKind::Choice;
}

std::string jsonString(std::string_view s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

const char* kindName(SettingKind k) {
  switch (k) {
    case SettingKind::Integer:
      return "integer";
    case SettingKind::Real:
      return "real";
    case SettingKind::Boolean:
      return "boolean";
    case SettingKind::Choice:
      return "choice";
    case SettingKind::Text:
      return "text";
    case SettingKind::IdList:
      return "ids";
  }
  return "";
}

// A number in JSON: whole numbers in full (2^63 as int64's top), others
// with 17 significant digits so that they read back to the same double.
std::string jsonNumber(double v) {
  if (v == kInt64Max) return "9223372036854775807";
  std::ostringstream s;
  if (v == std::floor(v) && std::abs(v) < kInt64Max)
    s << static_cast<long long>(v);
  else {
    s.precision(17);
    s << v;
  }
  return s.str();
}

void writeSetting(std::ostringstream& o, const SettingSpec& s) {
  o << "{\"name\": " << jsonString(s.name) << ", \"keyword\": " << jsonString(s.keyword)
    << ", \"kind\": " << jsonString(kindName(s.kind)) << ", \"default\": ";
  if (s.kind == SettingKind::Text)
    o << jsonString(s.defaultText);
  else if (s.kind == SettingKind::IdList)
    o << "[]";
  else if (s.kind == SettingKind::Boolean)
    o << (s.defaultValue != 0.0 ? "true" : "false");
  else
    o << jsonNumber(s.defaultValue);
  o << ", \"minimum\": " << jsonNumber(s.minimum) << ", \"maximum\": " << jsonNumber(s.maximum)
    << ", \"choices\": [";
  for (uint32_t i = 0; i < s.choices.count; ++i)
    o << (i ? ", " : "") << jsonString(s.choices.names[i]);
  o << "], \"group\": " << jsonString(s.group)
    << ", \"advanced\": " << (s.advanced ? "true" : "false") << ", \"unit\": " << jsonString(s.unit)
    << ", \"doc\": " << jsonString(s.doc) << "}";
}

}  // namespace

const SettingSpec* findSetting(std::string_view key) {
  for (const SettingSpec& s : kSettings)
    if (key == s.name || key == s.keyword) return &s;
  return nullptr;
}

bool inRange(Setting id, double v) {
  const SettingSpec& s = settingSpec(id);
  if (!(v >= s.minimum && v <= s.maximum)) return false;
  return !whole(s.kind) || v == std::floor(v);
}

double clampSetting(Setting id, double v) {
  const SettingSpec& s = settingSpec(id);
  if (std::isnan(v)) return v;
  return v < s.minimum ? s.minimum : (v > s.maximum ? s.maximum : v);
}

int64_t clampSetting(Setting id, int64_t v) {
  const SettingSpec& s = settingSpec(id);
  // Both bounds are exact in a double (kInt64Max stands for 2^63 - 1).
  const auto lo = static_cast<int64_t>(s.minimum);
  const int64_t hi = s.maximum >= kInt64Max ? INT64_MAX : static_cast<int64_t>(s.maximum);
  return v < lo ? lo : (v > hi ? hi : v);
}

std::string formatSettingNumber(double v) {
  if (v == kMaxRays) return "2^62";
  if (v == kInt64Max) return "2^63-1";
  std::ostringstream s;
  if (v == std::floor(v) && std::abs(v) < 1e15)
    s << static_cast<long long>(v);
  else
    s << v;
  return s.str();
}

std::string rangeError(Setting id, double v) {
  if (inRange(id, v)) return {};
  const SettingSpec& s = settingSpec(id);
  std::string what = whole(s.kind) ? "a whole number in" : "in";
  return std::string(s.name) + " is " + formatSettingNumber(v) + "; it must be " + what + " [" +
         formatSettingNumber(s.minimum) + ", " + formatSettingNumber(s.maximum) + "]";
}

std::string wholeRangeError(Setting id, int64_t v) {
  if (clampSetting(id, v) == v) return {};
  const SettingSpec& s = settingSpec(id);
  return std::string(s.name) + " is " + std::to_string(v) + "; it must be a whole number in [" +
         formatSettingNumber(s.minimum) + ", " + formatSettingNumber(s.maximum) + "]";
}

std::string settingsTableJson() {
  std::ostringstream o;
  o << "{\"settings\": [";
  for (size_t i = 0; i < std::size(kSettings); ++i) {
    o << (i ? ",\n  " : "\n  ");
    writeSetting(o, kSettings[i]);
  }
  o << "],\n\"strategies\": [";
  for (size_t i = 0; i < std::size(kStrategies); ++i) {
    const StrategySpec& s = kStrategies[i];
    o << (i ? ",\n  " : "\n  ") << "{\"name\": " << jsonString(s.name) << ", \"value\": " << i
      << ", \"subdivides\": " << (s.criterion ? "true" : "false")
      << ", \"paper\": " << jsonString(s.paper) << ", \"doc\": " << jsonString(s.doc) << "}";
  }
  o << "]}\n";
  return o.str();
}

}  // namespace hemirad
