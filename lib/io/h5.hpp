// Thin RAII layer over the HDF5 C API: typed datasets and attributes, creation without
// object timestamps (so identical runs give identical files), and reads that check class,
// rank and shape, reporting problems as "FILE: what is wrong".
#pragma once
#include <hdf5.h>

#include <cstdint>
#include <string>
#include <vector>

namespace gouge::h5 {

class Handle {
 public:
  Handle() = default;
  explicit Handle(hid_t id) : id_(id) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& o) noexcept : id_(o.id_) { o.id_ = -1; }
  Handle& operator=(Handle&& o) noexcept;
  ~Handle();
  hid_t id() const { return id_; }
  bool valid() const { return id_ >= 0; }
  hid_t release() &&;  // gives up ownership without closing

 private:
  hid_t id_ = -1;
};

struct Shape {
  std::vector<hsize_t> dims;
  std::size_t count() const;
};

// A file open for writing (created new) or reading; every error names the file.
class File {
 public:
  static File create(const std::string& path);
  // A file built in memory (HDF5's core driver, nothing touches the disk); `path` names it in
  // errors. image() gives its bytes, for lib/io's atomic writers to put on disk themselves:
  // a disk that fills up then fails in one write(2) with ENOSPC instead of deep inside
  // HDF5's flush and close.
  static File create_in_memory(const std::string& path);
  static File open_read(const std::string& path);
  std::string image();
  const std::string& path() const { return path_; }
  hid_t id() const { return handle_.id(); }
  void flush();
  void close();

 private:
  std::string path_;
  Handle handle_;
};

// Writing.
Handle create_group(const File& f, const std::string& path);  // creates missing parents
void write(const File& f, const std::string& path, const std::vector<double>& data, const Shape& shape);
void write(const File& f, const std::string& path, const std::vector<std::int64_t>& data, const Shape& shape);
void write(const File& f, const std::string& path, const std::vector<std::int32_t>& data, const Shape& shape);
void write(const File& f, const std::string& path, const std::vector<std::int8_t>& data, const Shape& shape);
void write_string(const File& f, const std::string& path, const std::string& text);
// A one-dimensional dataset of fixed-width UTF-8 strings (a text column of a table).
void write_strings(const File& f, const std::string& path, const std::vector<std::string>& values);
void set_attr(const File& f, const std::string& object, const std::string& name, const std::string& value);
void set_attr(const File& f, const std::string& object, const std::string& name, double value);
// H5MD's `unit` attribute: a variable-length UTF-8 string, which h5py hands to Python readers
// as str (MDAnalysis looks units up by str; a fixed-length string arrives as bytes).
void set_unit(const File& f, const std::string& object, const std::string& unit);
void set_attr(const File& f, const std::string& object, const std::string& name, std::int64_t value);
void set_attr(const File& f, const std::string& object, const std::string& name,
              const std::vector<std::string>& values);
void set_attr(const File& f, const std::string& object, const std::string& name,
              const std::vector<std::int32_t>& values);

// Reading. `expect` gives the required dims; 0 means "any size" in that position.
bool exists(const File& f, const std::string& path);
Shape shape_of(const File& f, const std::string& path);
std::vector<double> read_doubles(const File& f, const std::string& path, const std::vector<hsize_t>& expect);
std::vector<std::int64_t> read_ints(const File& f, const std::string& path, const std::vector<hsize_t>& expect);
std::string read_string(const File& f, const std::string& path);
bool has_attr(const File& f, const std::string& object, const std::string& name);
// Any scalar attribute (string or number) as text; a 1-D array as its elements.
std::string attr_text(const File& f, const std::string& object, const std::string& name);
std::vector<std::string> attr_strings(const File& f, const std::string& object, const std::string& name);
// A scalar attribute stored as a number or as the text of one (finite, for attr_double);
// anything else is an Error naming the file.
double attr_double(const File& f, const std::string& object, const std::string& name);
std::int64_t attr_int(const File& f, const std::string& object, const std::string& name);
std::vector<std::string> attr_names(const File& f, const std::string& object);
std::vector<std::string> member_names(const File& f, const std::string& group);

}  // namespace gouge::h5
