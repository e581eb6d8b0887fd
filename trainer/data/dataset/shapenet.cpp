#include "trainer/data/dataset/shapenet.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <system_error>

#include "trainer/data/error.h"

namespace ptn::data {
namespace fs = std::filesystem;
namespace {

constexpr std::uintmax_t kMaxTextBytes = 256u << 20;  // all.csv is a few MB, taxonomy.json 100 kB
constexpr int kMaxJsonDepth = 64;

std::string read_text(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw DataError(path.string() + ": not a readable file");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) throw DataError(path.string() + ": cannot stat: " + ec.message());
  if (size > kMaxTextBytes)
    throw DataError(path.string() + ": larger than " + std::to_string(kMaxTextBytes) + " bytes");
  std::ifstream in(path, std::ios::binary);
  std::string text(static_cast<std::size_t>(size), '\0');
  if (!in || !in.read(text.data(), static_cast<std::streamsize>(size)))
    throw DataError(path.string() + ": cannot read");
  return text;
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

// The comma-separated words of a synset name, trimmed.
std::vector<std::string> name_words(std::string_view name) {
  std::vector<std::string> words;
  std::size_t start = 0;
  while (start <= name.size()) {
    const std::size_t comma = std::min(name.find(',', start), name.size());
    const auto word = trim(name.substr(start, comma - start));
    if (!word.empty()) words.emplace_back(word);
    start = comma + 1;
  }
  return words;
}

std::string short_name(const std::string& name) {
  const auto words = name_words(name);
  return words.empty() ? name : words.front();
}

bool is_synset_id(const std::string& s) {
  return s.size() == 8 && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// The entries of a directory, sorted by name; throws on I/O errors.
std::vector<fs::directory_entry> sorted_entries(const fs::path& dir) {
  std::error_code ec;
  fs::directory_iterator it(dir, ec);
  if (ec) throw DataError(dir.string() + ": cannot list: " + ec.message());
  std::vector<fs::directory_entry> entries;
  for (; it != fs::directory_iterator(); it.increment(ec)) {
    if (ec) throw DataError(dir.string() + ": cannot list: " + ec.message());
    entries.push_back(*it);
  }
  if (ec) throw DataError(dir.string() + ": cannot list: " + ec.message());
  std::sort(entries.begin(), entries.end(),
            [](const auto& a, const auto& b) { return a.path().filename().string() < b.path().filename().string(); });
  return entries;
}

bool is_file(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}
bool is_dir(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}

// all.csv: (synset, model) -> split; columns found by their header names.
std::map<std::pair<std::string, std::string>, Split> read_split_file(const fs::path& path) {
  const std::string text = read_text(path);
  std::map<std::pair<std::string, std::string>, Split> splits;
  std::size_t synset_col = 0, model_col = 0, split_col = 0, columns = 0;
  std::size_t line_no = 0, start = 0;
  while (start < text.size()) {
    const std::size_t newline = std::min(text.find('\n', start), text.size());
    const auto line = trim(std::string_view(text).substr(start, newline - start));
    start = newline + 1;
    ++line_no;
    if (line.empty()) continue;
    std::vector<std::string_view> fields;
    std::size_t from = 0;
    while (true) {
      const std::size_t comma = line.find(',', from);
      fields.push_back(
          trim(line.substr(from, comma == std::string_view::npos ? std::string_view::npos : comma - from)));
      if (comma == std::string_view::npos) break;
      from = comma + 1;
    }
    const std::string where = path.string() + ":" + std::to_string(line_no);
    if (columns == 0) {  // the header line
      auto column = [&](const char* name) {
        const auto it = std::find(fields.begin(), fields.end(), name);
        if (it == fields.end()) throw DataError(where + ": header has no '" + name + "' column");
        return static_cast<std::size_t>(it - fields.begin());
      };
      synset_col = column("synsetId");
      model_col = column("modelId");
      split_col = column("split");
      columns = fields.size();
      continue;
    }
    if (fields.size() != columns)
      throw DataError(where + ": " + std::to_string(fields.size()) + " fields, the header has " +
                      std::to_string(columns));
    const std::string split = lower(fields[split_col]);
    Split s;
    if (split == "train") {
      s = Split::Train;
    } else if (split == "val" || split == "validation") {
      s = Split::Val;
    } else if (split == "test") {
      s = Split::Test;
    } else {
      throw DataError(where + ": unknown split '" + std::string(fields[split_col]) + "'");
    }
    // all.csv drops leading zeros of synset ids in some releases.
    std::string synset(fields[synset_col]);
    if (!synset.empty() && synset.size() < 8) synset.insert(0, 8 - synset.size(), '0');
    splits[{synset, std::string(fields[model_col])}] = s;
  }
  if (columns == 0) throw DataError(path.string() + ": empty split file");
  return splits;
}

void check_shares(const SplitOptions& o, const std::string& what) {
  if (!(o.test_share >= 0 && o.val_share >= 0 && o.test_share + o.val_share <= 1))
    throw DataError(what + ": split shares test " + std::to_string(o.test_share) + ", val " +
                    std::to_string(o.val_share) + " must be >= 0 and sum to at most 1");
}

}  // namespace

const char* split_name(Split split) {
  switch (split) {
    case Split::Train: return "train";
    case Split::Val: return "val";
    case Split::Test: return "test";
  }
  return "train";
}

Split hash_split(std::string_view model_id, double test_share, double val_share) {
  // Reducing modulo 10000 uses every bit of the hash; its top bits alone barely
  // change between ids that differ only in their last characters.
  const std::uint64_t bucket = fnv1a64(model_id) % 10000;
  const auto test_end = static_cast<std::uint64_t>(std::llround(test_share * 10000));
  const auto val_end = static_cast<std::uint64_t>(std::llround((test_share + val_share) * 10000));
  if (bucket < test_end) return Split::Test;
  if (bucket < val_end) return Split::Val;
  return Split::Train;
}

const std::vector<ShapeNetCategory>& paper_categories() {
  static const std::vector<ShapeNetCategory> table = {
      {"02691156", "airplane,aeroplane,plane"},
      {"02828884", "bench"},
      {"02933112", "cabinet,dresser"},
      {"02958343", "car,auto,automobile,machine,motorcar"},
      {"03001627", "chair"},
      {"03211117", "display,video display"},
      {"03636649", "lamp"},
      {"03691459", "loudspeaker,speaker,speaker unit,loudspeaker system,speaker system"},
      {"04090263", "rifle"},
      {"04256520", "sofa,couch,lounge"},
      {"04379243", "table"},
      {"04401088", "telephone,phone,telephone set"},
      {"04530566", "vessel,watercraft"},
  };
  return table;
}

const std::vector<ShapeNetCategory>& paper_unseen_categories() {
  static const std::vector<ShapeNetCategory> table = {
      {"02818832", "bed"},
      {"02871439", "bookshelf"},
      {"02933112", "cabinet,dresser"},
      {"03790512", "motorcycle,bike"},
      {"04468005", "train,railroad train"},
  };
  return table;
}

std::vector<ShapeNetCategory> read_taxonomy(const fs::path& path) {
  const std::string text = read_text(path);
  nlohmann::json doc;
  try {
    // Bounded nesting, so a hostile file cannot exhaust the stack.
    doc = nlohmann::json::parse(text, [](int depth, nlohmann::json::parse_event_t, nlohmann::json&) {
      if (depth > kMaxJsonDepth) throw DataError("nested deeper than " + std::to_string(kMaxJsonDepth));
      return true;
    });
  } catch (const nlohmann::json::exception& e) {
    throw DataError(path.string() + ": invalid JSON: " + e.what());
  } catch (const DataError& e) {
    throw DataError(path.string() + ": " + e.what());
  }
  if (!doc.is_array()) throw DataError(path.string() + ": expected an array of synsets");
  std::vector<ShapeNetCategory> out;
  for (std::size_t i = 0; i < doc.size(); ++i) {
    const auto& entry = doc[i];
    if (!entry.is_object() || !entry.contains("synsetId") || !entry["synsetId"].is_string() ||
        !entry.contains("name") || !entry["name"].is_string())
      throw DataError(path.string() + ": entry " + std::to_string(i) + " lacks a string synsetId or name");
    out.push_back({entry["synsetId"].get<std::string>(), entry["name"].get<std::string>()});
  }
  return out;
}

ShapeNetScan scan_shapenet(const fs::path& root, const ShapeNetOptions& options) {
  const std::string rname = root.string();
  if (!is_dir(root)) throw DataError(rname + ": not a directory");
  check_shares(options.split, rname);
  const fs::path taxonomy = root / "taxonomy.json";
  std::map<std::string, std::string> names;  // synset -> name; the first entry of a synset wins
  if (is_file(taxonomy)) {
    for (const auto& c : read_taxonomy(taxonomy)) names.emplace(c.synset, c.name);
  } else {
    for (const auto* table : {&paper_categories(), &paper_unseen_categories()})
      for (const auto& c : *table) names.emplace(c.synset, c.name);
  }

  std::vector<ShapeNetCategory> present;  // synset folders under the root
  for (const auto& e : sorted_entries(root)) {
    const std::string id = e.path().filename().string();
    if (!is_synset_id(id) || !is_dir(e.path())) continue;
    const auto it = names.find(id);
    present.push_back({id, it != names.end() ? it->second : id});
  }
  if (present.empty()) throw DataError(rname + ": no synset folders (eight-digit names), not a ShapeNetCore root");

  std::set<std::string> chosen;
  if (options.select.empty()) {
    for (const auto& c : present) chosen.insert(c.synset);
  }
  for (const auto& selector : options.select) {
    const std::string want = lower(trim(selector));
    bool found = false;
    for (const auto& c : present) {
      const auto words = name_words(c.name);
      if (c.synset == want || lower(c.name) == want ||
          std::any_of(words.begin(), words.end(), [&](const std::string& w) { return lower(w) == want; })) {
        chosen.insert(c.synset);
        found = true;
      }
    }
    if (!found) {
      std::string have;
      for (const auto& c : present) have += (have.empty() ? "" : ", ") + c.synset + " " + short_name(c.name);
      throw DataError(rname + ": no synset matches '" + selector + "'; it has: " + (have.empty() ? "none" : have));
    }
  }

  std::map<std::pair<std::string, std::string>, Split> official;
  const bool use_file = !options.split.split_file.empty();
  if (use_file) official = read_split_file(options.split.split_file);

  ShapeNetScan scan;
  for (const auto& c : present) {
    if (chosen.count(c.synset) == 0) continue;
    scan.categories.push_back(c);
    for (const auto& e : sorted_entries(root / c.synset)) {
      if (!is_dir(e.path())) continue;
      ModelEntry m;
      m.synset = c.synset;
      m.category = short_name(c.name);
      m.model_id = e.path().filename().string();
      const fs::path v2 = e.path() / "models" / "model_normalized.obj";
      const fs::path v1 = e.path() / "model.obj";
      if (is_file(v2)) {
        m.mesh = v2;
        m.layout = "v2";
        m.up = "+y";  // ShapeNetCore v2 README: up +Y, front -Z
        m.front = "-z";
      } else if (is_file(v1)) {
        m.mesh = v1;
        m.layout = "v1";
        m.up = "+y";  // ShapeNetCore v1 README: up +Y, front +X
        m.front = "+x";
      } else {
        scan.skipped.push_back(e.path().string() + ": no models/model_normalized.obj or model.obj");
        continue;
      }
      if (use_file) {
        const auto it = official.find({m.synset, m.model_id});
        if (it == official.end()) {
          scan.skipped.push_back(e.path().string() + ": not in " + options.split.split_file.string());
          continue;
        }
        m.split = it->second;
      } else {
        m.split = hash_split(m.model_id, options.split.test_share, options.split.val_share);
      }
      scan.models.push_back(std::move(m));
    }
  }
  return scan;
}

std::vector<ModelEntry> scan_mesh_inputs(const fs::path& path, const SplitOptions& split) {
  const std::string name = path.string();
  check_shares(split, name);
  if (!split.split_file.empty()) throw DataError(name + ": a split file applies to ShapeNet scans only");
  auto is_mesh = [](const fs::path& p) {
    const std::string ext = lower(p.extension().string());
    return ext == ".obj" || ext == ".off";
  };
  std::vector<fs::path> meshes;
  if (is_dir(path)) {
    std::error_code ec;
    fs::recursive_directory_iterator it(path, ec);  // does not follow directory links: no cycles
    if (ec) throw DataError(name + ": cannot list: " + ec.message());
    for (; it != fs::recursive_directory_iterator(); it.increment(ec)) {
      if (ec) throw DataError(name + ": cannot list: " + ec.message());
      if (is_mesh(it->path()) && is_file(it->path())) meshes.push_back(it->path());
    }
    if (ec) throw DataError(name + ": cannot list: " + ec.message());
    std::sort(meshes.begin(), meshes.end(),
              [](const fs::path& a, const fs::path& b) { return a.generic_string() < b.generic_string(); });
  } else if (is_file(path)) {
    const std::string text = read_text(path);
    std::size_t start = 0, line_no = 0;
    while (start < text.size()) {
      const std::size_t newline = std::min(text.find('\n', start), text.size());
      const auto line = trim(std::string_view(text).substr(start, newline - start));
      start = newline + 1;
      ++line_no;
      if (line.empty() || line.front() == '#') continue;
      const fs::path p = fs::path(line).is_absolute() ? fs::path(line) : path.parent_path() / fs::path(line);
      const std::string where = name + ":" + std::to_string(line_no);
      if (!is_file(p)) throw DataError(where + ": '" + p.string() + "' is not a file");
      if (!is_mesh(p)) throw DataError(where + ": '" + p.string() + "' is not an .obj or .off file");
      meshes.push_back(p);
    }
  } else {
    throw DataError(name + ": neither a directory nor a list file");
  }
  if (meshes.empty()) throw DataError(name + ": no .obj or .off meshes found");

  std::set<std::string> used;
  std::vector<ModelEntry> out;
  for (const auto& mesh : meshes) {
    ModelEntry m;
    const std::string stem = mesh.stem().string();
    m.model_id = stem;
    for (int n = 2; !used.insert(m.model_id).second; ++n) m.model_id = stem + "_" + std::to_string(n);
    m.category = mesh.parent_path().filename().string();
    if (m.category.empty()) m.category = "mesh";
    m.mesh = mesh;
    m.layout = "mesh";  // assumed in the v2 convention: up +Y, front -Z
    m.split = hash_split(m.model_id, split.test_share, split.val_share);
    out.push_back(std::move(m));
  }
  return out;
}

}  // namespace ptn::data
