#pragma once

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "ice_ridge_dem/engine/vector.h"

namespace ice_ridge_dem
{
/// A saved state that cannot be read back: it ends early, its tables do not have this build's
/// columns, or it does not belong to the world it is loaded into. The message says which.
class StateError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// Appends a state to a byte buffer, value by value with explicit sizes, in this machine's byte
/// order (a checkpoint records the order in its header, see checkpoint_file.h). A table is written
/// as its column count and then each column: a type tag, the element size, the element count and
/// the elements, so that a reader built with other columns refuses it instead of misreading it.
class StateWriter
{
public:
  void u8(std::uint8_t v) { raw(&v, 1); }
  void u32(std::uint32_t v) { raw(&v, sizeof v); }
  void u64(std::uint64_t v) { raw(&v, sizeof v); }
  void f64(double v) { raw(&v, sizeof v); }
  void vec3(const Vec3& v) { raw(v.data(), 3 * sizeof(double)); }
  void text(const std::string& s)
  {
    u64(s.size());
    raw(s.data(), s.size());
  }
  /// A table's column count, written before its columns.
  void columns(std::uint32_t count) { u32(count); }
  template <typename T>
  void column(const std::vector<T>& c)
  {
    u8(tagOf<T>());
    u32(static_cast<std::uint32_t>(elementSize<T>()));
    u64(c.size());
    raw(c.data(), c.size() * elementSize<T>());
  }
  const std::string& bytes() const { return bytes_; }

  /// One letter per element type a column may hold (a new type needs a letter of its own).
  template <typename T>
  static constexpr char tagOf()
  {
    if constexpr (std::is_same_v<T, Vec3>)
      return 'v';
    else if constexpr (std::is_floating_point_v<T>)
      return 'f';
    else if constexpr (std::is_enum_v<T>)
      return 'e';
    else if constexpr (std::is_signed_v<T>)
      return 'i';
    else
      return 'u';
  }
  template <typename T>
  static constexpr std::size_t elementSize()
  {
    if constexpr (std::is_same_v<T, Vec3>)
      return 3 * sizeof(double);  // Eigen keeps a Vector3d as three packed doubles
    else
    {
      static_assert(std::is_trivially_copyable_v<T>, "a column holds plain values");
      return sizeof(T);
    }
  }

private:
  void raw(const void* data, std::size_t size)
  {
    if (size > 0)
      bytes_.append(static_cast<const char*>(data), size);
  }
  std::string bytes_;
};

/// Reads what a StateWriter wrote, in the same order; throws StateError when the bytes end early
/// or a table's columns differ from the ones this build writes. `what` names the value in messages.
class StateReader
{
public:
  StateReader(const char* data, std::size_t size) : data_(data), size_(size) {}

  std::uint8_t u8(const char* what)
  {
    std::uint8_t v;
    raw(&v, 1, what);
    return v;
  }
  std::uint32_t u32(const char* what)
  {
    std::uint32_t v;
    raw(&v, sizeof v, what);
    return v;
  }
  std::uint64_t u64(const char* what)
  {
    std::uint64_t v;
    raw(&v, sizeof v, what);
    return v;
  }
  double f64(const char* what)
  {
    double v;
    raw(&v, sizeof v, what);
    return v;
  }
  Vec3 vec3(const char* what)
  {
    Vec3 v;
    raw(v.data(), 3 * sizeof(double), what);
    return v;
  }
  std::string text(const char* what)
  {
    const std::uint64_t n = u64(what);
    need(n, what);
    std::string s(data_ + at_, n);
    at_ += n;
    return s;
  }
  /// A table's column count: throws unless it is `expected`, this build's.
  void columns(const char* table, std::uint32_t expected)
  {
    const std::uint32_t count = u32(table);
    if (count != expected)
      throw StateError(std::string("its ") + table + " table has " + std::to_string(count) +
                       " columns where this build has " + std::to_string(expected) +
                       " (saved by another version of the engine)");
  }
  template <typename T>
  void column(std::vector<T>& c, const char* table)
  {
    const char tag = static_cast<char>(u8(table));
    const std::uint32_t element = u32(table);
    if (tag != StateWriter::tagOf<T>() || element != StateWriter::elementSize<T>())
      throw StateError(std::string("a column of its ") + table + " table holds other values than this build's " +
                       "(saved by another version of the engine)");
    const std::uint64_t n = u64(table);
    if (n > (size_ - at_) / element)
      throw StateError(std::string("it ends inside its ") + table + " table");
    c.resize(n);
    raw(c.data(), n * element, table);
  }
  bool atEnd() const { return at_ == size_; }
  /// Bytes left to read: a count of elements that cannot fit in them is corrupt.
  std::size_t remaining() const { return size_ - at_; }

private:
  void need(std::uint64_t n, const char* what) const
  {
    if (n > size_ - at_)
      throw StateError(std::string("it ends inside ") + what);
  }
  void raw(void* out, std::size_t n, const char* what)
  {
    need(n, what);
    if (n > 0)
      std::memcpy(out, data_ + at_, n);
    at_ += n;
  }
  const char* data_;
  std::size_t size_;
  std::size_t at_ = 0;
};
}  // namespace ice_ridge_dem
