// `merge`: shard CSVs back into one, in run order, streaming (two passes: check, then write).
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "implab/atomic_file.h"
#include "implab/run_log.h"
#include "implab/scenario_io.h"
#include "implab/sweep.h"

namespace implab {

namespace {

[[noreturn]] void refuseMerge(const std::string& msg) {
  throw ScenarioError("merge", "merge: " + msg);
}

// A shard opened for reading, or refused with the system's reason (openInputFile's message).
std::ifstream openShard(const std::string& path) {
  try {
    return openInputFile(path, "shard", "merge");
  } catch (const ScenarioError& e) {
    refuseMerge(e.what());
  }
}

// One CSV record per call (RFC 4180: a quoted field may hold line breaks), without its newline.
bool readRecord(std::istream& in, std::string* rec) {
  rec->clear();
  std::string line;
  if (!std::getline(in, line)) return false;
  *rec = line;
  auto quotes = [](const std::string& s) {
    size_t n = 0;
    for (char c : s) n += c == '"';
    return n;
  };
  size_t q = quotes(line);
  while (q % 2 == 1 && std::getline(in, line)) {
    *rec += '\n';
    *rec += line;
    q += quotes(line);
  }
  return true;
}

// Fields of a CSV record: commas outside quotes, plus one.
size_t fieldCount(const std::string& rec) {
  size_t n = 1;
  bool quoted = false;
  for (char c : rec) {
    if (c == '"') quoted = !quoted;
    if (c == ',' && !quoted) ++n;
  }
  return n;
}

long runOf(const std::string& rec, const std::string& file) {
  long r = -1;
  const auto comma = rec.find(',');
  const auto res = std::from_chars(
      rec.data(), rec.data() + (comma == std::string::npos ? rec.size() : comma), r);
  if (res.ec != std::errc() || r < 0)
    refuseMerge("'" + file + "': a row does not start with a run index");
  return r;
}

struct Shard {
  std::string path;
  std::ifstream in;
  std::string head;   // the current record
  long run = -1;      // its run index; -1 at the end
  size_t fields = 0;  // the header's
  // A record cut short (a shard still being written, a copy that stopped) is refused: it lacks
  // fields, or the line end every row of a sweep's CSV has.
  void advance() {
    if (!readRecord(in, &head)) {
      run = -1;
      return;
    }
    run = runOf(head, path);
    const size_t got = fieldCount(head);
    if (in.eof() || got != fields)
      refuseMerge("'" + path + "': row " + std::to_string(run) + " is cut short (" +
                  std::to_string(got) + " of " + std::to_string(fields) + " fields" +
                  (in.eof() ? ", no line end" : "") + ")");
  }
};

// Each shard from its start: its header (the same for all), then its first row. Called once per
// pass, so each shard is opened once and read twice.
void startShards(std::vector<Shard>& shards, std::string* header) {
  header->clear();
  for (auto& s : shards) {
    s.in.clear();
    s.in.seekg(0);
    if (!s.in)
      refuseMerge("'" + s.path + "' cannot be read again from its start: a shard must be a " +
                  "regular file (merge reads it twice: to check, then to write)");
    std::string h;
    if (!readRecord(s.in, &h)) refuseMerge("'" + s.path + "' is empty");
    if (header->empty()) *header = h;
    if (h != *header)
      refuseMerge("'" + s.path + "' has other columns than '" + shards.front().path +
                  "': not the same sweep");
    s.fields = fieldCount(h);
    s.advance();
  }
}

// Walks the shards in run order, calling emit for each record; refuses a gap or a duplicate.
template <class Emit>
void walk(std::vector<Shard>& shards, long runs, Emit emit) {
  for (long r = 0; r < runs; ++r) {
    Shard* from = nullptr;
    for (auto& s : shards) {
      if (s.run >= 0 && s.run < r)
        refuseMerge("'" + s.path + "': row " + std::to_string(s.run) +
                    " is duplicated or out of order");
      if (s.run == r) {
        if (from)
          refuseMerge("row " + std::to_string(r) + " is in both '" + from->path + "' and '" +
                      s.path + "'");
        from = &s;
      }
    }
    if (!from)
      refuseMerge("row " + std::to_string(r) + " of " + std::to_string(runs) +
                  " is missing (a shard not given, or cut short?)");
    emit(from->head);
    from->advance();
  }
  for (auto& s : shards)
    if (s.run >= 0)
      refuseMerge("'" + s.path + "': row " + std::to_string(s.run) + " is beyond the sweep's " +
                  std::to_string(runs) + " runs or repeated");
}

}  // namespace

MergeSummary mergeSweepShards(const std::vector<std::string>& paths, const std::string& out,
                              const std::string& version) {
  if (paths.empty()) refuseMerge("no shard given");
  // The records: one sweep (same identity), one shard count, each shard once.
  nlohmann::ordered_json identity;
  long shard_n = 0;
  double wall = 0.0;
  std::vector<long> seen;
  nlohmann::ordered_json sources = nlohmann::ordered_json::array();
  std::vector<Shard> shards;
  for (const auto& p : paths) {
    // The shard itself first: a missing CSV is named as such, not by its record.
    Shard shard;
    shard.path = p;
    shard.in = openShard(p);
    shards.push_back(std::move(shard));
    const std::string rp = recordPathFor(p);
    std::ifstream in(rp, std::ios::binary);
    if (!in)
      refuseMerge("'" + p + "' has no record '" + rp +
                  "' beside it: cannot tell which sweep it is");
    nlohmann::ordered_json rec;
    try {
      rec = nlohmann::ordered_json::parse(in);
    } catch (const std::exception& e) {
      refuseMerge("'" + rp + "' is not a sweep record: " + e.what());
    }
    if (!rec.contains("sweep") || !rec.contains("output") || !rec["output"].contains("shard"))
      refuseMerge("'" + rp + "' is not a sweep record");
    if (identity.is_null()) identity = rec["sweep"];
    if (rec["sweep"] != identity)
      refuseMerge("'" + p + "' is from another sweep than '" + paths.front() +
                  "' (base scenario, grid, random, seed or version of the columns differ)");
    long k = 0, n = 0;
    try {
      parseShard(rec["output"]["shard"].get<std::string>(), &k, &n);
    } catch (const std::exception&) {
      refuseMerge("'" + rp + "' has no valid shard K/N");
    }
    if (shard_n == 0) shard_n = n;
    if (n != shard_n)
      refuseMerge("'" + p + "' is shard " + std::to_string(k) + "/" + std::to_string(n) +
                  ", the others are of " + std::to_string(shard_n));
    for (long s : seen)
      if (s == k)
        refuseMerge("shard " + std::to_string(k) + "/" + std::to_string(n) + " is given twice");
    seen.push_back(k);
    if (rec["output"].contains("wall_clock_s") && rec["output"]["wall_clock_s"].is_number())
      wall += rec["output"]["wall_clock_s"].get<double>();
    sources.push_back(std::filesystem::path(p).filename().string());
  }
  if (!identity.contains("runs") || !identity["runs"].is_number_integer())
    refuseMerge("the records do not say how many runs the sweep has");
  const long runs = identity["runs"].get<long>();

  // Pass 1: check every row is there once, before anything is written.
  std::string header;
  startShards(shards, &header);
  walk(shards, runs, [](const std::string&) {});
  // Pass 2: write.
  MergeSummary summary;
  startShards(shards, &header);
  OutputStream stream(out);
  stream.write(header + "\n");
  walk(shards, runs, [&](const std::string& rec) {
    stream.write(rec);
    stream.write("\n");
    ++summary.rows;
  });
  nlohmann::ordered_json record;
  record["sweep"] = identity;
  nlohmann::ordered_json o;
  o["shard"] = "1/1";
  o["csv"] = stream.toStdout() ? "-" : std::filesystem::path(out).filename().string();
  o["rows"] = summary.rows;
  o["merged_from"] = sources;
  o["version"] = version;
  o["wall_clock_s"] = wall;  // the shards' sum
  record["output"] = o;
  summary.record = record;
  if (const std::string rp = recordPathBeside(out); !rp.empty())
    writeFileAtomically(rp, record.dump(2) + "\n");
  stream.commit();
  return summary;
}

}  // namespace implab
