// Prints a libFuzzer dictionary of every field name of the vehicle, terrain and scenario schemas
// (leaf names and group names, each as `"name:"`), plus the enum tokens. Used by scripts/fuzz.sh.
#include <cstdio>
#include <set>
#include <string>

#include "trackdyn/core/terrain.hpp"
#include "trackdyn/core/vehicle.hpp"
#include "trackdyn/scenarios/planar_scenario.hpp"

int main() {
  using namespace trackdyn;
  std::set<std::string> words;
  auto add_rows = [&](const std::vector<schema::DocRow>& rows) {
    for (const auto& r : rows) {
      std::string path = r.path;
      std::size_t start = 0;
      while (true) {  // every segment of the dotted path is a key
        const auto dot = path.find('.', start);
        words.insert(path.substr(start, dot - start) + ":");
        if (dot == std::string::npos) break;
        start = dot + 1;
      }
      if (r.type.rfind("one of: ", 0) == 0) {  // enum tokens
        std::string list = r.type.substr(8);
        std::size_t s = 0;
        while (true) {
          const auto comma = list.find(", ", s);
          words.insert(" " + list.substr(s, comma - s));
          if (comma == std::string::npos) break;
          s = comma + 2;
        }
      }
    }
  };
  add_rows(schema::describe<Vehicle>());
  add_rows(schema::describe<Terrain>());
  add_rows(schema::describe<dynamics::Scenario>());
  for (const char* w : {"true", "false", "1e308", "-1e308", "5e-324", "nan", ".inf", "---", "[", "]", "{", "}", "\"",
                        "'", "&a", "*a", "<<:", "\n  ", "\n- "})
    words.insert(w);
  int i = 0;
  for (const auto& w : words) {
    std::string esc;
    for (char ch : w) {
      if (ch == '"' || ch == '\\') esc += '\\';
      if (ch == '\n') {
        esc += "\\x0A";
        continue;
      }
      esc += ch;
    }
    std::printf("kw%d=\"%s\"\n", i++, esc.c_str());
  }
}
