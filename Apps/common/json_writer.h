#pragma once
// A minimal JSON writer for reports (objects, arrays, strings, numbers, booleans).
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

namespace biomesh
{
namespace io
{
class JsonWriter
{
public:
  JsonWriter& begin_object(const char* key = nullptr) { return open(key, '{'); }
  JsonWriter& end_object() { return close('}'); }
  JsonWriter& begin_array(const char* key = nullptr) { return open(key, '['); }
  JsonWriter& end_array() { return close(']'); }
  JsonWriter& value(const char* key, const std::string& v)
  {
    prefix(key);
    Out << quote(v);
    return *this;
  }
  JsonWriter& value(const char* key, const char* v) { return value(key, std::string(v)); }
  JsonWriter& value(const char* key, double v)
  {
    prefix(key);
    if (std::isfinite(v))
    {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.10g", v);
      Out << buf;
    }
    else
    {
      Out << "null";
    }
    return *this;
  }
  JsonWriter& value(const char* key, long long v)
  {
    prefix(key);
    Out << v;
    return *this;
  }
  JsonWriter& value(const char* key, int v) { return value(key, (long long)v); }
  JsonWriter& value(const char* key, long v) { return value(key, (long long)v); }
  JsonWriter& value(const char* key, bool v)
  {
    prefix(key);
    Out << (v ? "true" : "false");
    return *this;
  }
  std::string str() const { return Out.str() + "\n"; }

private:
  static std::string quote(const std::string& s)
  {
    std::string r = "\"";
    for (char c : s)
    {
      switch (c)
      {
        case '"':
          r += "\\\"";
          break;
        case '\\':
          r += "\\\\";
          break;
        case '\n':
          r += "\\n";
          break;
        case '\t':
          r += "\\t";
          break;
        default:
          if (static_cast<unsigned char>(c) < 0x20)
          {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", c);
            r += buf;
          }
          else
          {
            r += c;
          }
      }
    }
    return r + "\"";
  }
  void prefix(const char* key)
  {
    if (!First.empty())
    {
      if (!First.back())
        Out << ",";
      First.back() = false;
      Out << "\n" << std::string(2 * First.size(), ' ');
    }
    if (key)
      Out << quote(key) << ": ";
  }
  JsonWriter& open(const char* key, char c)
  {
    prefix(key);
    Out << c;
    First.push_back(true);
    return *this;
  }
  JsonWriter& close(char c)
  {
    const bool empty = First.back();
    First.pop_back();
    if (!empty)
      Out << "\n" << std::string(2 * First.size(), ' ');
    Out << c;
    return *this;
  }
  std::ostringstream Out;
  std::vector<bool> First;
};
} // namespace io
} // namespace biomesh
