#include "engine/io/checkpoint.h"

#include <set>

#include "engine/core/check.h"

namespace lemca::io {
namespace {

const std::set<std::string> kReservedRoot = {"format", "format_version", "code_version",
                                             "created_utc"};

std::string Source(const Checkpoint& c) { return c.source.empty() ? "checkpoint" : c.source; }

template <typename Map>
const typename Map::mapped_type& Get(const Checkpoint& c, const Map& map, std::string_view key,
                                     const char* kind) {
  const auto it = map.find(std::string(key));
  if (it == map.end()) {
    throw Error(Source(c) + ": checkpoint has no " + kind + " '" + std::string(key) + "'");
  }
  return it->second;
}

// splits an attribute key "/a/b/name" into its owner "/a/b" and name "name".
std::pair<std::string, std::string> SplitKey(const std::string& file, const std::string& key) {
  const size_t slash = key.rfind('/');
  if (key.empty() || key[0] != '/' || slash == key.size() - 1) {
    throw Error(file + ": invalid checkpoint attribute key '" + key + "'");
  }
  return {slash == 0 ? "/" : key.substr(0, slash), key.substr(slash + 1)};
}

// applies `set(object, name)` to the attribute owner of `key`, creating a group if needed.
template <typename Set>
void SetAttr(h5::Group& root, const std::string& key, Set set) {
  const auto [owner, name] = SplitKey(root.file(), key);
  if (owner == "/" && kReservedRoot.count(name) > 0) {
    throw Error(root.file() + ": checkpoint key '" + key + "' is a reserved root attribute");
  }
  if (root.IsDataset(owner)) {
    h5::Dataset ds = root.OpenDataset(owner);
    set(ds, name);
  } else {
    h5::Group g = root.CreateGroup(owner);
    set(g, name);
  }
}

// collects the attributes of one object into the checkpoint maps.
void ReadAttrs(const h5::Object& object, Checkpoint* out) {
  for (const std::string& name : object.AttrNames()) {
    if (object.path() == "/" && kReservedRoot.count(name) > 0) continue;
    const std::string key = (object.path() == "/" ? "/" : object.path() + "/") + name;
    switch (object.TypeOfAttr(name)) {
      case h5::AttrType::kString:
        out->strings[key] = object.GetString(name);
        break;
      case h5::AttrType::kDouble:
        out->numbers[key] = object.GetDouble(name);
        break;
      case h5::AttrType::kInt:
        out->integers[key] = object.GetInt(name);
        break;
      case h5::AttrType::kInts:
        out->int_lists[key] = object.GetInts(name);
        break;
      default:
        throw Error(object.Where() + ": attribute '" + name +
                    "' has a type a checkpoint does not hold");
    }
  }
}

void ReadGroup(const h5::Group& group, Checkpoint* out) {
  ReadAttrs(group, out);
  for (const std::string& child : group.Children()) {
    const std::string path = group.Resolve(child);
    if (group.IsGroup(path)) {
      ReadGroup(group.OpenGroup(path), out);
      continue;
    }
    const h5::Dataset ds = group.OpenDataset(path);
    ReadAttrs(ds, out);
    // float32 datasets are buffers, float64 ones double buffers; both are flattened.
    const std::string dtype = ds.dtype();
    if (dtype == "f4") {
      out->buffers[path] = group.Read<float>(path);
    } else if (dtype == "f8") {
      out->double_buffers[path] = group.Read<double>(path);
    } else {
      throw Error(ds.Where() + ": a checkpoint holds float buffers, found " + dtype);
    }
  }
}

}  // namespace

const std::vector<float>& Checkpoint::Buffer(std::string_view key) const {
  return Get(*this, buffers, key, "buffer");
}
const std::vector<double>& Checkpoint::DoubleBuffer(std::string_view key) const {
  return Get(*this, double_buffers, key, "double buffer");
}
const std::string& Checkpoint::String(std::string_view key) const {
  return Get(*this, strings, key, "string");
}
double Checkpoint::Number(std::string_view key) const { return Get(*this, numbers, key, "number"); }
int64_t Checkpoint::Integer(std::string_view key) const {
  return Get(*this, integers, key, "integer");
}
const std::vector<int64_t>& Checkpoint::IntList(std::string_view key) const {
  return Get(*this, int_lists, key, "integer list");
}

void WriteCheckpoint(const std::filesystem::path& path, const Checkpoint& checkpoint) {
  h5::File::Publish(path, kCheckpointFormat, [&](h5::Group& root) {
    // datasets first: attribute keys may name a dataset as their owner.
    for (const auto& [key, values] : checkpoint.buffers) root.Write(key, values);
    for (const auto& [key, values] : checkpoint.double_buffers) {
      if (checkpoint.buffers.count(key) > 0) {
        throw Error(path.string() + ": checkpoint key '" + key + "' is both kinds of buffer");
      }
      root.Write(key, values);
    }
    for (const auto& [key, value] : checkpoint.strings) {
      SetAttr(root, key, [&](h5::Object& o, const std::string& n) { o.SetString(n, value); });
    }
    for (const auto& [key, value] : checkpoint.numbers) {
      SetAttr(root, key, [&](h5::Object& o, const std::string& n) { o.SetDouble(n, value); });
    }
    for (const auto& [key, value] : checkpoint.integers) {
      SetAttr(root, key, [&](h5::Object& o, const std::string& n) { o.SetInt(n, value); });
    }
    for (const auto& [key, value] : checkpoint.int_lists) {
      SetAttr(root, key, [&](h5::Object& o, const std::string& n) { o.SetInts(n, value); });
    }
  });
}

Checkpoint ReadCheckpoint(const std::filesystem::path& path) {
  const h5::File file = h5::File::Open(path, kCheckpointFormat);
  Checkpoint checkpoint;
  checkpoint.source = path.string();
  ReadGroup(file, &checkpoint);
  return checkpoint;
}

}  // namespace lemca::io
