#include "granfd/formats/archive.hpp"

#include <cstdint>
#include <cstring>
#include <set>

#include "granfd/core/error.hpp"
#include "hdf5.hpp"

namespace granfd {

const std::vector<double>& Archive::number_array(const std::string& key, const std::string& where) const {
  const auto it = numbers.find(key);
  if (it == numbers.end()) throw FormatError(where + ": " + key + " is missing");
  return it->second;
}

double Archive::number(const std::string& key, const std::string& where) const {
  const auto& v = number_array(key, where);
  if (v.size() != 1) throw FormatError(where + ": " + key + " has " + std::to_string(v.size()) + " values, expected 1");
  return v[0];
}

const std::string& Archive::text(const std::string& key, const std::string& where) const {
  const auto it = texts.find(key);
  if (it == texts.end()) throw FormatError(where + ": " + key + " is missing");
  return it->second;
}

void Archive::add(const Archive& other, const std::string& prefix) {
  for (const auto& [k, v] : other.numbers) numbers[prefix + k] = v;
  for (const auto& [k, v] : other.texts) texts[prefix + k] = v;
}

Archive Archive::under(const std::string& prefix) const {
  Archive out;
  for (auto it = numbers.lower_bound(prefix); it != numbers.end() && it->first.starts_with(prefix); ++it)
    out.numbers[it->first.substr(prefix.size())] = it->second;
  for (auto it = texts.lower_bound(prefix); it != texts.end() && it->first.starts_with(prefix); ++it)
    out.texts[it->first.substr(prefix.size())] = it->second;
  return out;
}

namespace {

void put_size(std::string& out, std::uint64_t n) { out.append(reinterpret_cast<const char*>(&n), sizeof n); }

struct ByteReader {
  const std::string& bytes;
  const std::string& where;
  std::size_t at = 0;
  std::uint64_t size() {
    std::uint64_t n = 0;
    take(&n, sizeof n);
    return n;
  }
  void take(void* into, std::size_t n) {
    if (bytes.size() - at < n) throw FormatError(where + ": truncated archive bytes");
    std::memcpy(into, bytes.data() + at, n);
    at += n;
  }
  std::string string() {
    const std::uint64_t n = size();
    if (bytes.size() - at < n) throw FormatError(where + ": truncated archive bytes");
    std::string s = bytes.substr(at, n);
    at += n;
    return s;
  }
};

// Each group is read once: a second hard link to a group already read (a cycle, or a group linked
// twice) is refused, as the walk would otherwise repeat it without end or read it twice.
void read_group(hid_t group, const std::string& prefix, Archive& out, const std::string& where,
                std::set<haddr_t>& seen) {
  for (const auto& name : hdf5::members(group)) {
    const std::string key = prefix.empty() ? name : prefix + "/" + name;
    if (hdf5::is_group(group, name)) {
      auto child = hdf5::open_group(group, name, where);
      H5O_info_t info{};
      if (H5Oget_info(child.id(), &info) < 0 || !seen.insert(info.addr).second)
        throw FormatError(where + ": group " + key + " is a second link to a group already read (a cycle?)");
      read_group(child.id(), key, out, where, seen);
      continue;
    }
    auto ds = hdf5::open_dataset(group, name, where);
    if (hdf5::type_class(ds.id()) == H5T_FLOAT) {
      out.numbers[key] = hdf5::read_all<double>(ds.id(), where + ": " + key);
    } else {
      const auto bytes = hdf5::read_all<std::int8_t>(ds.id(), where + ": " + key);
      std::string text(bytes.size(), '\0');
      for (std::size_t k = 0; k < bytes.size(); ++k) text[k] = static_cast<char>(bytes[k]);
      out.texts[key] = std::move(text);
    }
  }
}

}  // namespace

std::string to_bytes(const Archive& archive) {
  std::string out;
  put_size(out, archive.numbers.size());
  for (const auto& [key, values] : archive.numbers) {
    put_size(out, key.size()), out += key;
    put_size(out, values.size());
    out.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(double));
  }
  put_size(out, archive.texts.size());
  for (const auto& [key, text] : archive.texts) put_size(out, key.size()), out += key, put_size(out, text.size()), out += text;
  return out;
}

Archive from_bytes(const std::string& bytes, const std::string& where) {
  Archive a;
  ByteReader in{bytes, where};
  for (std::uint64_t n = in.size(), k = 0; k < n; ++k) {
    std::string key = in.string();
    const std::uint64_t count = in.size();
    if (count > (bytes.size() - in.at) / sizeof(double)) throw FormatError(where + ": truncated archive bytes");
    std::vector<double> values(count);
    in.take(values.data(), count * sizeof(double));
    a.numbers[std::move(key)] = std::move(values);
  }
  for (std::uint64_t n = in.size(), k = 0; k < n; ++k) {
    std::string key = in.string();
    a.texts[std::move(key)] = in.string();
  }
  return a;
}

void write_archive(const std::filesystem::path& path, const std::string& root, const std::string& kind,
                   const Archive& archive) {
  const std::string where = path.string();
  hdf5::silence_library_errors();
  auto file = hdf5::create_file(path);
  auto group = hdf5::create_group(file.id(), root, where);
  hdf5::write_string_attribute(group.id(), "kind", kind, where);
  for (const auto& [key, values] : archive.numbers)
    hdf5::write_fixed(group.id(), key, H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, {values.size()}, values.data(), where);
  for (const auto& [key, text] : archive.texts)
    hdf5::write_fixed(group.id(), key, H5T_NATIVE_INT8, H5T_STD_I8LE, {text.size()}, text.data(), where);
  hdf5::written([&] { return H5Fflush(file.id(), H5F_SCOPE_LOCAL); }, where, "cannot flush");
}

Archive read_archive(const std::filesystem::path& path, const std::string& root, const std::string& kind) {
  const std::string where = path.string();
  hdf5::silence_library_errors();
  auto file = hdf5::open_file(path);
  if (!hdf5::is_group(file.id(), root))
    throw FormatError(where + ": not a " + kind + " (no " + root + " group)");
  auto group = hdf5::open_group(file.id(), root, where);
  if (!hdf5::has_attribute(group.id(), "kind") ||
      hdf5::read_string_attribute(group.id(), "kind", where + ": " + root) != kind)
    throw FormatError(where + ": " + root + " is not a " + kind);
  Archive a;
  std::set<haddr_t> seen;
  H5O_info_t info{};
  if (H5Oget_info(group.id(), &info) >= 0) seen.insert(info.addr);
  read_group(group.id(), "", a, where, seen);
  return a;
}

}  // namespace granfd
