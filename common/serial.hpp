#pragma once
// Checkpoints as bytes: every value in binary, exactly (a double is its 8 bytes, never text), each
// field tagged with its name so that a reader that expects another layout says which field it
// met. A struct joins by one function that lists its fields, written once for writing and
// reading both:
//
//   template <class Archive, class P>   // P is Particles or const Particles
//   void fields(Archive& a, P& p) { a("x", p.x); a("y", p.y); ... }
//
// found by argument-dependent lookup, so a new field is one line there; field_count<T>() lets
// that file assert that the list names every member of an aggregate.

#include <array>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <deque>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <unordered_map>
#include <utility>
#include <vector>

namespace gannet::serial {

/// FNV-1a, 64 bits, of `bytes`, continuing from `seed` (the hash of what came before).
constexpr std::uint64_t kFnvSeed = 14695981039346656037ull;
inline std::uint64_t fnv1a(std::string_view bytes, std::uint64_t seed = kFnvSeed) {
  for (const char c : bytes) seed = (seed ^ static_cast<unsigned char>(c)) * 1099511628211ull;
  return seed;
}

/// A checkpoint that cannot be read: truncated, corrupt, or of another layout.
class FormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace detail {
/// Converts to anything, to count the members of an aggregate by brace initialisation.
struct AnyField {
  template <class T>
  operator T&() const;
};
template <class T, class... A>
concept brace_constructible = requires {
  T{std::declval<A>()...};
};
}  // namespace detail

/// The number of members of the aggregate T (as Boost.PFR counts them).
template <class T, class... A>
constexpr std::size_t field_count() {
  static_assert(std::is_aggregate_v<T>, "field_count needs an aggregate");
  if constexpr (detail::brace_constructible<T, A..., detail::AnyField>)
    return field_count<T, A..., detail::AnyField>();
  else
    return sizeof...(A);
}

/// Values that are written as their bytes: numbers, enums, and arrays of them.
template <class T>
concept Raw = (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) || std::is_enum_v<T>;
template <class T>
struct is_std_array : std::false_type {};
template <class T, std::size_t N>
struct is_std_array<std::array<T, N>> : std::true_type {};
template <class T>
concept Plain = Raw<T> ||(is_std_array<T>::value&& Raw<typename T::value_type>);

class Writer;
class Reader;

/// A struct that lists its fields with fields(Archive&, T&).
template <class T>
concept Listed = requires(Writer& w, const T& t) {
  fields(w, t);
};

/// Builds a checkpoint's bytes in memory.
class Writer {
 public:
  /// One named field.
  template <class T>
  void operator()(std::string_view name, const T& value) {
    tag(name);
    put(value);
  }

  template <Plain T>
  void put(const T& v) {
    raw(&v, sizeof(T));
  }
  void put(bool v) { put(static_cast<std::uint8_t>(v ? 1 : 0)); }
  void put(const std::string& s) {
    put(static_cast<std::uint64_t>(s.size()));
    raw(s.data(), s.size());
  }
  template <Plain T>
  void put(const std::vector<T>& v) {
    put(static_cast<std::uint64_t>(v.size()));
    raw(v.data(), v.size() * sizeof(T));
  }
  void put(const std::vector<bool>&) = delete;  // not contiguous: use std::vector<char>
  template <class T>
  requires(!Plain<T>) void put(const std::vector<T>& v) {
    put(static_cast<std::uint64_t>(v.size()));
    for (const T& e : v) put(e);
  }
  template <class T>
  void put(const std::deque<T>& v) {
    put(static_cast<std::uint64_t>(v.size()));
    for (const T& e : v) put(e);
  }
  template <class T>
  void put(const std::optional<T>& v) {
    put(v.has_value());
    if (v) put(*v);
  }
  template <class K, class V>
  void put(const std::pair<K, V>& p) {
    put(p.first);
    put(p.second);
  }
  /// An unordered map is written sorted by key, so that equal maps give equal bytes.
  template <class K, class V>
  void put(const std::unordered_map<K, V>& m) {
    put(std::map<K, V>(m.begin(), m.end()));
  }
  template <class K, class V>
  void put(const std::map<K, V>& m) {
    put(static_cast<std::uint64_t>(m.size()));
    for (const auto& [k, v] : m) put(k), put(v);
  }
  template <Listed T>
  void put(const T& t) {
    fields(*this, t);
  }

  /// A field's name, checked by the reader.
  void tag(std::string_view name) {
    put(static_cast<std::uint8_t>(name.size()));
    raw(name.data(), name.size());
  }
  void raw(const void* data, std::size_t size) {
    bytes_.append(static_cast<const char*>(data), size);
  }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

/// Reads what a Writer wrote, checking every tag and every length against what is left.
class Reader {
 public:
  /// @param bytes the checkpoint, kept by the caller while the Reader lives; @param source names
  /// it in errors.
  Reader(std::string_view bytes, std::string source) : bytes_(bytes), source_(std::move(source)) {}

  template <class T>
  void operator()(std::string_view name, T& value) {
    tag(name);
    get(value);
  }

  template <Plain T>
  void get(T& v) {
    raw(&v, sizeof(T));
  }
  void get(bool& v) {
    std::uint8_t b = 0;
    get(b);
    if (b > 1) fail("a boolean is neither 0 nor 1");
    v = b == 1;
  }
  void get(std::string& s) {
    const std::size_t n = count(1);
    s.assign(bytes_.data() + at_, n);
    at_ += n;
  }
  template <Plain T>
  void get(std::vector<T>& v) {
    const std::size_t n = count(sizeof(T));
    v.resize(n);
    raw(v.data(), n * sizeof(T));
  }
  template <class T>
  requires(!Plain<T>) void get(std::vector<T>& v) {
    const std::size_t n = count(1);
    v.clear();
    v.reserve(n);
    for (std::size_t i = 0; i < n; ++i) get(v.emplace_back());
  }
  template <class T>
  void get(std::deque<T>& v) {
    const std::size_t n = count(1);
    v.clear();
    for (std::size_t i = 0; i < n; ++i) get(v.emplace_back());
  }
  template <class T>
  void get(std::optional<T>& v) {
    bool has = false;
    get(has);
    if (has)
      get(v.emplace());
    else
      v.reset();
  }
  template <class K, class V>
  void get(std::pair<K, V>& p) {
    get(p.first);
    get(p.second);
  }
  template <class K, class V>
  void get(std::unordered_map<K, V>& m) {
    std::map<K, V> sorted;
    get(sorted);
    m.clear();
    m.reserve(sorted.size());
    m.insert(sorted.begin(), sorted.end());
  }
  template <class K, class V>
  void get(std::map<K, V>& m) {
    const std::size_t n = count(1);
    m.clear();
    for (std::size_t i = 0; i < n; ++i) {
      K k{};
      V v{};
      get(k), get(v);
      m.emplace(std::move(k), std::move(v));
    }
  }
  template <Listed T>
  void get(T& t) {
    fields(*this, t);
  }

  /// Reads a field's name; throws FormatError when it is not `name`.
  void tag(std::string_view name) {
    std::uint8_t n = 0;
    get(n);
    need(n);
    const std::string_view found = bytes_.substr(at_, n);
    at_ += n;
    if (found != name)
      fail("field '" + std::string(found) + "' where '" + std::string(name) +
           "' was expected: the checkpoint was written by another version of gannet");
  }
  void raw(void* data, std::size_t size) {
    need(size);
    if (size > 0) std::memcpy(data, bytes_.data() + at_, size);
    at_ += size;
  }
  /// Bytes not read yet.
  std::size_t left() const { return bytes_.size() - at_; }
  [[noreturn]] void fail(const std::string& what) const {
    throw FormatError(source_ + ": " + what + " (at byte " + std::to_string(at_) + ")");
  }

 private:
  void need(std::size_t size) const {
    if (size > left()) fail("truncated");
  }
  /// A count of elements of at least `element_size` bytes each, checked against what is left.
  std::size_t count(std::size_t element_size) {
    std::uint64_t n = 0;
    get(n);
    if (n > left() / element_size) fail("a count larger than the checkpoint");
    return static_cast<std::size_t>(n);
  }

  std::string_view bytes_;
  std::string source_;
  std::size_t at_ = 0;
};

}  // namespace gannet::serial
