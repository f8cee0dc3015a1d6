#include "autodrone/planner/scen.hpp"

#include <charconv>
#include <fstream>
#include <iterator>

namespace autodrone::planner {
namespace {

std::string where(std::string_view source, int line) { return std::string(source) + ":" + std::to_string(line); }

template <class T>
T number(std::string_view s, std::string_view source, int line, const char* field) {
  T v{};
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size())
    throw MapError(where(source, line) + ": " + field + " is not a number: \"" + std::string(s) + "\"");
  return v;
}

}  // namespace

std::vector<ScenQuery> parse_scen(std::string_view text, std::string_view source) {
  std::vector<ScenQuery> out;
  int line = 0;
  bool first_content = true;
  std::size_t at = 0;
  while (at <= text.size()) {
    const std::size_t nl = text.find('\n', at);
    std::string_view l = text.substr(at, nl == std::string_view::npos ? std::string_view::npos : nl - at);
    at = nl == std::string_view::npos ? text.size() + 1 : nl + 1;
    ++line;
    while (!l.empty() && (l.back() == '\r' || l.back() == ' ' || l.back() == '\t')) l.remove_suffix(1);
    if (l.find_first_not_of(" \t") == std::string_view::npos) continue;
    if (first_content) {
      first_content = false;
      if (l.rfind("version", 0) == 0) continue;  // "version 1" or "version 1.0"
    }
    // Tabs separate the fields when there are any (a map name may then hold a
    // space); otherwise runs of spaces do.
    const char sep = l.find('\t') != std::string_view::npos ? '\t' : ' ';
    std::vector<std::string_view> f;
    for (std::size_t i = 0; i <= l.size();) {
      const std::size_t j = std::min(l.find(sep, i), l.size());
      if (j > i || sep == '\t') f.push_back(l.substr(i, j - i));
      i = j + 1;
    }
    if (f.size() != 9)
      throw MapError(where(source, line) + ": expected 9 fields (bucket, map, width, height, start x, start y, goal x, goal y, optimal length), got " +
                     std::to_string(f.size()));
    ScenQuery q;
    q.line = line;
    q.bucket = number<int>(f[0], source, line, "the bucket");
    q.map = std::string(f[1]);
    q.width = number<int>(f[2], source, line, "the map width");
    q.height = number<int>(f[3], source, line, "the map height");
    q.start = {number<int>(f[4], source, line, "start x"), number<int>(f[5], source, line, "start y")};
    q.goal = {number<int>(f[6], source, line, "goal x"), number<int>(f[7], source, line, "goal y")};
    q.optimal = number<double>(f[8], source, line, "the optimal length");
    if (q.width < 1 || q.height < 1) throw MapError(where(source, line) + ": the map size must be positive");
    for (const Cell& c : {q.start, q.goal})
      if (c.x < 0 || c.y < 0 || c.x >= q.width || c.y >= q.height)
        throw MapError(where(source, line) + ": cell (" + std::to_string(c.x) + ", " + std::to_string(c.y) + ") lies outside its " +
                       std::to_string(q.width) + " x " + std::to_string(q.height) + " map");
    out.push_back(std::move(q));
  }
  return out;
}

std::vector<ScenQuery> load_scen(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw MapError(file.string() + ": cannot open");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return parse_scen(text, file.string());
}

std::pair<Vec2, Vec2> scen_endpoints(const ScenQuery& q, double p) {
  return {Vec2((q.start.x + 0.5) * p, (q.height - 1 - q.start.y + 0.5) * p), Vec2((q.goal.x + 0.5) * p, (q.height - 1 - q.goal.y + 0.5) * p)};
}

void check_scen_matches(const std::vector<ScenQuery>& queries, const Grid& grid, std::string_view source) {
  for (const ScenQuery& q : queries)
    if (q.width != grid.width() || q.height != grid.height())
      throw MapError(where(source, q.line) + ": query is for a " + std::to_string(q.width) + "x" + std::to_string(q.height) + " map, the map is " +
                     std::to_string(grid.width()) + "x" + std::to_string(grid.height()));
}

}  // namespace autodrone::planner
