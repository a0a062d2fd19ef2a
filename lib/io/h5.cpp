#include "io/h5.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "config/schema.hpp"
#include "core/error.hpp"

namespace gouge::h5 {

namespace {

[[noreturn]] void fail(const File& f, const std::string& what) { throw Error(f.path() + ": " + what); }

struct SilenceHdf5 {
  SilenceHdf5() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }
};
const SilenceHdf5 silence_hdf5_errors;

Handle no_times_dcpl() {
  Handle p(H5Pcreate(H5P_DATASET_CREATE));
  H5Pset_obj_track_times(p.id(), false);
  return p;
}

Handle open_object(const File& f, const std::string& path) {
  Handle h(H5Oopen(f.id(), path.c_str(), H5P_DEFAULT));
  if (!h.valid()) fail(f, "missing " + path);
  return h;
}

std::string parent_of(const std::string& path) {
  const auto slash = path.rfind('/');
  return slash == 0 || slash == std::string::npos ? "/" : path.substr(0, slash);
}

void write_raw(const File& f, const std::string& path, hid_t type, const void* data, const Shape& shape) {
  create_group(f, parent_of(path));
  std::vector<hsize_t> dims = shape.dims;
  Handle space(dims.empty() ? H5Screate(H5S_SCALAR)
                            : H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr));
  Handle dcpl = no_times_dcpl();
  Handle ds(H5Dcreate2(f.id(), path.c_str(), type, space.id(), H5P_DEFAULT, dcpl.id(), H5P_DEFAULT));
  if (!ds.valid()) fail(f, "cannot create dataset " + path);
  if (shape.count() > 0 && H5Dwrite(ds.id(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    fail(f, "cannot write dataset " + path);
}

std::string dims_text(const std::vector<hsize_t>& d) {
  std::string s = "(";
  for (std::size_t k = 0; k < d.size(); ++k) s += (k ? "," : "") + std::to_string(d[k]);
  return s + ")";
}

// Checkpoint numbers are IEEE floats or plain integers of 1 to 8 bytes. Refusing any other
// bit layout keeps damaged type messages away from HDF5's converters (HDF5 1.10.8 smashes its
// stack converting some of them; docs/fuzzing.md).
bool standard_number(hid_t type) {
  const hid_t known[] = {H5T_IEEE_F32LE, H5T_IEEE_F32BE, H5T_IEEE_F64LE, H5T_IEEE_F64BE, H5T_STD_I8LE,
                         H5T_STD_I8BE,   H5T_STD_I16LE,  H5T_STD_I16BE,  H5T_STD_I32LE,  H5T_STD_I32BE,
                         H5T_STD_I64LE,  H5T_STD_I64BE,  H5T_STD_U8LE,   H5T_STD_U8BE,   H5T_STD_U16LE,
                         H5T_STD_U16BE,  H5T_STD_U32LE,  H5T_STD_U32BE,  H5T_STD_U64LE,  H5T_STD_U64BE};
  for (hid_t k : known)
    if (H5Tequal(type, k) > 0) return true;
  return false;
}

// The declared shape must be backed by stored bytes: a damaged dataspace can declare 1e15
// elements in a small file, and reading would allocate room for all of them first. Data in
// other files (external or virtual layouts) is refused: a checkpoint is one file.
void check_storage(const File& f, const std::string& path, hid_t ds, hid_t type, const Shape& shape) {
  Handle dcpl(H5Dget_create_plist(ds));
  const H5D_layout_t layout = H5Pget_layout(dcpl.id());
  if (layout == H5D_VIRTUAL || H5Pget_external_count(dcpl.id()) != 0)
    fail(f, path + " keeps its data in other files, which a checkpoint does not");
  const std::size_t count = shape.count();
  if (count == 0) return;
  const double declared = static_cast<double>(count) * static_cast<double>(H5Tget_size(type));
  const double stored = static_cast<double>(H5Dget_storage_size(ds));
  // deflate, the strongest filter in use, cannot compress more than about 1032:1
  const double limit = H5Pget_nfilters(dcpl.id()) > 0 ? 1100.0 * stored : stored;
  if (declared > limit)
    fail(f, path + " declares " + std::to_string(count) + " values but the file holds only " +
                std::to_string(static_cast<long long>(stored)) + " bytes of them (damaged or truncated file)");
}

Handle open_dataset_checked(const File& f, const std::string& path, H5T_class_t want,
                            const std::vector<hsize_t>& expect, Shape& shape) {
  if (!exists(f, path)) fail(f, "missing dataset " + path);
  Handle ds(H5Dopen2(f.id(), path.c_str(), H5P_DEFAULT));
  if (!ds.valid()) fail(f, path + " is not a dataset");
  Handle type(H5Dget_type(ds.id()));
  const H5T_class_t cls = H5Tget_class(type.id());
  if (cls != want && !(want == H5T_FLOAT && cls == H5T_INTEGER))
    fail(f, path + " has the wrong type (expected " + (want == H5T_FLOAT ? "numbers" : "integers") + ")");
  if (!standard_number(type.id())) fail(f, path + " has an unsupported number format");
  shape = shape_of(f, path);
  check_storage(f, path, ds.id(), type.id(), shape);
  bool ok = shape.dims.size() == expect.size();
  for (std::size_t k = 0; ok && k < expect.size(); ++k) ok = expect[k] == 0 || expect[k] == shape.dims[k];
  if (!ok) {
    std::string want_text = "(";
    for (std::size_t k = 0; k < expect.size(); ++k)
      want_text += (k ? "," : "") + (expect[k] ? std::to_string(expect[k]) : std::string("any"));
    fail(f, path + " has shape " + dims_text(shape.dims) + ", expected " + want_text + ")");
  }
  return ds;
}

}  // namespace

hid_t Handle::release() && {
  const hid_t id = id_;
  id_ = -1;
  return id;
}

Handle& Handle::operator=(Handle&& o) noexcept {
  if (this != &o) {
    this->~Handle();
    id_ = o.id_;
    o.id_ = -1;
  }
  return *this;
}

Handle::~Handle() {
  if (id_ < 0) return;
  switch (H5Iget_type(id_)) {
    case H5I_FILE: H5Fclose(id_); break;
    case H5I_GROUP: H5Gclose(id_); break;
    case H5I_DATASET: H5Dclose(id_); break;
    case H5I_DATASPACE: H5Sclose(id_); break;
    case H5I_DATATYPE: H5Tclose(id_); break;
    case H5I_ATTR: H5Aclose(id_); break;
    case H5I_GENPROP_LST: H5Pclose(id_); break;
    default: H5Oclose(id_); break;
  }
  id_ = -1;
}

std::size_t Shape::count() const {
  std::size_t n = 1;
  for (auto d : dims) n *= d;
  return n;
}

File File::create(const std::string& path) {
  File f;
  f.path_ = path;
  Handle fcpl(H5Pcreate(H5P_FILE_CREATE));
  f.handle_ = Handle(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl.id(), H5P_DEFAULT));
  if (!f.handle_.valid()) throw Error(path + ": cannot create file");
  return f;
}

File File::create_in_memory(const std::string& path) {
  File f;
  f.path_ = path;
  Handle fcpl(H5Pcreate(H5P_FILE_CREATE));
  Handle fapl(H5Pcreate(H5P_FILE_ACCESS));
  H5Pset_fapl_core(fapl.id(), 1 << 20, false);  // grow in 1 MB steps; no backing file
  // The name only has to be unique among open files: an input of the same name may be open.
  static long counter = 0;
  const std::string name = "gouge-memory-" + std::to_string(++counter);
  f.handle_ = Handle(H5Fcreate(name.c_str(), H5F_ACC_TRUNC, fcpl.id(), fapl.id()));
  if (!f.handle_.valid()) throw Error(path + ": cannot create file (in memory)");
  return f;
}

std::string File::image() {
  if (H5Fflush(handle_.id(), H5F_SCOPE_GLOBAL) < 0) throw Error(path_ + ": cannot complete the file");
  const ssize_t size = H5Fget_file_image(handle_.id(), nullptr, 0);
  if (size < 0) throw Error(path_ + ": cannot complete the file");
  std::string bytes(static_cast<std::size_t>(size), '\0');
  if (H5Fget_file_image(handle_.id(), bytes.data(), bytes.size()) != size)
    throw Error(path_ + ": cannot complete the file");
  return bytes;
}

File File::open_read(const std::string& path) {
  File f;
  f.path_ = path;
  if (std::FILE* probe = std::fopen(path.c_str(), "rb")) {
    std::fclose(probe);
  } else {
    throw Error(path + ": cannot open file (missing or unreadable)");
  }
  if (H5Fis_hdf5(path.c_str()) <= 0) throw Error(path + ": not an HDF5 file");
  f.handle_ = Handle(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  if (!f.handle_.valid()) throw Error(path + ": damaged or truncated HDF5 file");
  return f;
}

void File::flush() { H5Fflush(handle_.id(), H5F_SCOPE_GLOBAL); }
void File::close() {
  if (!handle_.valid()) return;
  // The handle is given up first: after a failed H5Fclose the id is not closed again (that
  // crashed libhdf5 on a full disk).
  const hid_t id = std::move(handle_).release();
  if (H5Fclose(id) < 0) throw Error(path_ + ": error while closing");
}

Handle create_group(const File& f, const std::string& path) {
  if (path == "/" || path.empty()) return Handle(H5Gopen2(f.id(), "/", H5P_DEFAULT));
  if (exists(f, path)) return Handle(H5Gopen2(f.id(), path.c_str(), H5P_DEFAULT));
  create_group(f, parent_of(path));
  Handle gcpl(H5Pcreate(H5P_GROUP_CREATE));
  H5Pset_obj_track_times(gcpl.id(), false);
  Handle g(H5Gcreate2(f.id(), path.c_str(), H5P_DEFAULT, gcpl.id(), H5P_DEFAULT));
  if (!g.valid()) fail(f, "cannot create group " + path);
  return g;
}

void write(const File& f, const std::string& path, const std::vector<double>& d, const Shape& s) {
  write_raw(f, path, H5T_NATIVE_DOUBLE, d.data(), s);
}
void write(const File& f, const std::string& path, const std::vector<std::int64_t>& d, const Shape& s) {
  write_raw(f, path, H5T_NATIVE_INT64, d.data(), s);
}
void write(const File& f, const std::string& path, const std::vector<std::int32_t>& d, const Shape& s) {
  write_raw(f, path, H5T_NATIVE_INT32, d.data(), s);
}
void write(const File& f, const std::string& path, const std::vector<std::int8_t>& d, const Shape& s) {
  write_raw(f, path, H5T_NATIVE_INT8, d.data(), s);
}

namespace {
Handle string_type(std::size_t length) {
  Handle t(H5Tcopy(H5T_C_S1));
  H5Tset_size(t.id(), std::max<std::size_t>(length, 1));
  H5Tset_strpad(t.id(), H5T_STR_NULLPAD);
  H5Tset_cset(t.id(), H5T_CSET_UTF8);
  return t;
}

void write_attr(const File& f, const std::string& object, const std::string& name, hid_t type,
                hid_t space, const void* data) {
  Handle obj = open_object(f, object);
  if (H5Aexists(obj.id(), name.c_str()) > 0) H5Adelete(obj.id(), name.c_str());
  Handle a(H5Acreate2(obj.id(), name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT));
  const bool empty = H5Sget_simple_extent_type(space) == H5S_NULL;
  if (!a.valid() || (!empty && H5Awrite(a.id(), type, data) < 0)) fail(f, "cannot write attribute " + object + "@" + name);
}
}  // namespace

void write_string(const File& f, const std::string& path, const std::string& text) {
  create_group(f, parent_of(path));
  Handle t = string_type(text.size());
  Handle space(H5Screate(H5S_SCALAR));
  Handle dcpl = no_times_dcpl();
  Handle ds(H5Dcreate2(f.id(), path.c_str(), t.id(), space.id(), H5P_DEFAULT, dcpl.id(), H5P_DEFAULT));
  const std::string padded = text.empty() ? std::string(1, '\0') : text;
  if (!ds.valid() || H5Dwrite(ds.id(), t.id(), H5S_ALL, H5S_ALL, H5P_DEFAULT, padded.data()) < 0)
    fail(f, "cannot write " + path);
}

void set_attr(const File& f, const std::string& object, const std::string& name, const std::string& value) {
  Handle t = string_type(value.size());
  Handle space(H5Screate(H5S_SCALAR));
  const std::string padded = value.empty() ? std::string(1, '\0') : value;
  write_attr(f, object, name, t.id(), space.id(), padded.data());
}

void set_unit(const File& f, const std::string& object, const std::string& unit) {
  Handle t(H5Tcopy(H5T_C_S1));
  H5Tset_size(t.id(), H5T_VARIABLE);
  H5Tset_cset(t.id(), H5T_CSET_UTF8);
  Handle space(H5Screate(H5S_SCALAR));
  const char* text = unit.c_str();
  write_attr(f, object, "unit", t.id(), space.id(), &text);
}

void set_attr(const File& f, const std::string& object, const std::string& name, double value) {
  Handle space(H5Screate(H5S_SCALAR));
  write_attr(f, object, name, H5T_NATIVE_DOUBLE, space.id(), &value);
}

void set_attr(const File& f, const std::string& object, const std::string& name, std::int64_t value) {
  Handle space(H5Screate(H5S_SCALAR));
  write_attr(f, object, name, H5T_NATIVE_INT64, space.id(), &value);
}

void set_attr(const File& f, const std::string& object, const std::string& name,
              const std::vector<std::string>& values) {
  std::size_t width = 1;
  for (const auto& v : values) width = std::max(width, v.size());
  std::vector<char> buf(values.size() * width, '\0');
  for (std::size_t k = 0; k < values.size(); ++k) values[k].copy(buf.data() + k * width, values[k].size());
  Handle t = string_type(width);
  const hsize_t n = values.size();
  Handle space(n ? H5Screate_simple(1, &n, nullptr) : H5Screate(H5S_NULL));
  write_attr(f, object, name, t.id(), space.id(), buf.data());
}

void write_strings(const File& f, const std::string& path, const std::vector<std::string>& values) {
  std::size_t width = 1;
  for (const auto& v : values) width = std::max(width, v.size());
  std::vector<char> buf(values.size() * width, '\0');
  for (std::size_t k = 0; k < values.size(); ++k) values[k].copy(buf.data() + k * width, values[k].size());
  Handle t = string_type(width);
  write_raw(f, path, t.id(), buf.data(), Shape{{static_cast<hsize_t>(values.size())}});
}

void set_attr(const File& f, const std::string& object, const std::string& name,
              const std::vector<std::int32_t>& values) {
  const hsize_t n = values.size();
  Handle space(n ? H5Screate_simple(1, &n, nullptr) : H5Screate(H5S_NULL));
  write_attr(f, object, name, H5T_NATIVE_INT32, space.id(), values.data());
}

bool exists(const File& f, const std::string& path) {
  // Check each link on the way down, as H5Lexists requires.
  std::string partial;
  std::stringstream parts(path);
  for (std::string piece; std::getline(parts, piece, '/');) {
    if (piece.empty()) continue;
    partial += "/" + piece;
    if (H5Lexists(f.id(), partial.c_str(), H5P_DEFAULT) <= 0) return false;
  }
  return true;
}

Shape shape_of(const File& f, const std::string& path) {
  Handle ds(H5Dopen2(f.id(), path.c_str(), H5P_DEFAULT));
  if (!ds.valid()) fail(f, path + " is not a dataset");
  Handle space(H5Dget_space(ds.id()));
  const int rank = H5Sget_simple_extent_ndims(space.id());
  if (rank < 0) fail(f, "cannot read the shape of " + path);
  Shape s;
  s.dims.resize(rank);
  H5Sget_simple_extent_dims(space.id(), s.dims.data(), nullptr);
  // So that Shape::count() cannot wrap around (a wrapped count would under-size buffers).
  double product = 1.0;
  for (auto d : s.dims) product *= static_cast<double>(d);
  if (product > 1e15) fail(f, path + " declares an impossible shape " + dims_text(s.dims));
  return s;
}

std::vector<double> read_doubles(const File& f, const std::string& path, const std::vector<hsize_t>& expect) {
  Shape shape;
  Handle ds = open_dataset_checked(f, path, H5T_FLOAT, expect, shape);
  std::vector<double> out(shape.count());
  if (!out.empty() && H5Dread(ds.id(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    fail(f, "cannot read " + path + " (damaged or truncated file)");
  return out;
}

std::vector<std::int64_t> read_ints(const File& f, const std::string& path, const std::vector<hsize_t>& expect) {
  Shape shape;
  Handle ds = open_dataset_checked(f, path, H5T_INTEGER, expect, shape);
  std::vector<std::int64_t> out(shape.count());
  if (!out.empty() && H5Dread(ds.id(), H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    fail(f, "cannot read " + path + " (damaged or truncated file)");
  return out;
}

std::string read_string(const File& f, const std::string& path) {
  if (!exists(f, path)) fail(f, "missing dataset " + path);
  Handle ds(H5Dopen2(f.id(), path.c_str(), H5P_DEFAULT));
  Handle t(H5Dget_type(ds.id()));
  if (H5Tget_class(t.id()) != H5T_STRING) fail(f, path + " is not a string");
  // The reads below fill a buffer for one string: a dataset of several would overrun it.
  Handle space(H5Dget_space(ds.id()));
  if (H5Sget_simple_extent_npoints(space.id()) != 1) fail(f, path + " should hold one string");
  if (H5Tis_variable_str(t.id()) <= 0) check_storage(f, path, ds.id(), t.id(), Shape{{1}});
  if (H5Tis_variable_str(t.id()) > 0) {
    char* value = nullptr;
    Handle mem(H5Tcopy(H5T_C_S1));
    H5Tset_size(mem.id(), H5T_VARIABLE);
    if (H5Dread(ds.id(), mem.id(), H5S_ALL, H5S_ALL, H5P_DEFAULT, &value) < 0) fail(f, "cannot read " + path);
    std::string s = value ? value : "";
    H5free_memory(value);
    return s;
  }
  std::vector<char> buf(H5Tget_size(t.id()) + 1, '\0');
  if (H5Dread(ds.id(), t.id(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) < 0) fail(f, "cannot read " + path);
  return std::string(buf.data());
}

bool has_attr(const File& f, const std::string& object, const std::string& name) {
  if (!exists(f, object) && object != "/") return false;
  Handle obj(H5Oopen(f.id(), object.c_str(), H5P_DEFAULT));
  return obj.valid() && H5Aexists(obj.id(), name.c_str()) > 0;
}

std::vector<std::string> attr_strings(const File& f, const std::string& object, const std::string& name) {
  Handle obj = open_object(f, object);
  Handle a(H5Aopen(obj.id(), name.c_str(), H5P_DEFAULT));
  if (!a.valid()) fail(f, "missing attribute " + object + "@" + name);
  Handle t(H5Aget_type(a.id()));
  Handle space(H5Aget_space(a.id()));
  const hssize_t n = H5Sget_simple_extent_type(space.id()) == H5S_NULL ? 0 : H5Sget_simple_extent_npoints(space.id());
  std::vector<std::string> out;
  if (n == 0) return out;
  const H5T_class_t cls = H5Tget_class(t.id());
  if (cls == H5T_STRING) {
    if (H5Tis_variable_str(t.id()) > 0) {
      std::vector<char*> ptrs(n, nullptr);
      Handle mem(H5Tcopy(H5T_C_S1));
      H5Tset_size(mem.id(), H5T_VARIABLE);
      H5Tset_cset(mem.id(), H5Tget_cset(t.id()));
      if (H5Aread(a.id(), mem.id(), ptrs.data()) < 0) fail(f, "cannot read attribute " + object + "@" + name);
      for (auto* p : ptrs) {
        out.emplace_back(p ? p : "");
        H5free_memory(p);
      }
    } else {
      const std::size_t width = H5Tget_size(t.id());
      // Attributes here are names and values of a few bytes; a damaged header can claim gigabytes.
      if (width == 0 || static_cast<double>(width) * n > 16e6)
        fail(f, "attribute " + object + "@" + name + " has an implausible size (damaged file)");
      std::vector<char> buf(width * n + 1, '\0');
      if (H5Aread(a.id(), t.id(), buf.data()) < 0) fail(f, "cannot read attribute " + object + "@" + name);
      for (hssize_t k = 0; k < n; ++k) {
        const char* p = buf.data() + k * width;
        std::size_t len = 0;
        while (len < width && p[len] != '\0') ++len;
        out.emplace_back(p, len);
      }
    }
  } else if (cls == H5T_FLOAT || cls == H5T_INTEGER) {
    if (!standard_number(t.id())) fail(f, "attribute " + object + "@" + name + " has an unsupported number format");
    // Integers are read as integers: through a double, 2^63 and above would not convert back.
    if (cls == H5T_INTEGER) {
      std::vector<long long> v(n);
      if (H5Aread(a.id(), H5T_NATIVE_LLONG, v.data()) < 0) fail(f, "cannot read attribute " + object + "@" + name);
      for (long long x : v) out.push_back(std::to_string(x));
    } else {
      std::vector<double> v(n);
      if (H5Aread(a.id(), H5T_NATIVE_DOUBLE, v.data()) < 0) fail(f, "cannot read attribute " + object + "@" + name);
      for (double x : v) out.push_back(format_double(x));
    }
  } else if (cls == H5T_ENUM && H5Tget_size(t.id()) == 1) {  // h5py booleans
    std::vector<std::int8_t> v(n);
    if (H5Aread(a.id(), H5T_NATIVE_INT8, v.data()) < 0) fail(f, "cannot read attribute " + object + "@" + name);
    for (auto x : v) out.push_back(x ? "true" : "false");
  } else {
    fail(f, "attribute " + object + "@" + name + " has an unsupported type");
  }
  return out;
}

std::string attr_text(const File& f, const std::string& object, const std::string& name) {
  auto v = attr_strings(f, object, name);
  if (v.size() != 1) fail(f, "attribute " + object + "@" + name + " should hold one value");
  return v[0];
}

double attr_double(const File& f, const std::string& object, const std::string& name) {
  const std::string text = attr_text(f, object, name);
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(v))
    fail(f, object + "@" + name + " is not a finite number ('" + text + "')");
  return v;
}

std::int64_t attr_int(const File& f, const std::string& object, const std::string& name) {
  const std::string text = attr_text(f, object, name);
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno == ERANGE)
    fail(f, object + "@" + name + " is not a 64-bit integer ('" + text + "')");
  return v;
}

std::vector<std::string> attr_names(const File& f, const std::string& object) {
  Handle obj = open_object(f, object);
  H5O_info_t info;
  if (H5Oget_info2(obj.id(), &info, H5O_INFO_NUM_ATTRS) < 0) fail(f, "cannot list attributes of " + object);
  std::vector<std::string> names;
  for (hsize_t k = 0; k < info.num_attrs; ++k) {
    const ssize_t len = H5Aget_name_by_idx(obj.id(), ".", H5_INDEX_NAME, H5_ITER_INC, k, nullptr, 0, H5P_DEFAULT);
    if (len < 0) fail(f, "cannot read the attribute names of " + object + " (damaged file)");
    std::string name(len, '\0');
    H5Aget_name_by_idx(obj.id(), ".", H5_INDEX_NAME, H5_ITER_INC, k, name.data(), len + 1, H5P_DEFAULT);
    names.push_back(name);
  }
  return names;
}

std::vector<std::string> member_names(const File& f, const std::string& group) {
  Handle g(H5Gopen2(f.id(), group.c_str(), H5P_DEFAULT));
  if (!g.valid()) fail(f, "missing group " + group);
  H5G_info_t info;
  if (H5Gget_info(g.id(), &info) < 0) fail(f, "cannot list group " + group + " (damaged file)");
  std::vector<std::string> names;
  for (hsize_t k = 0; k < info.nlinks; ++k) {
    const ssize_t len = H5Lget_name_by_idx(g.id(), ".", H5_INDEX_NAME, H5_ITER_INC, k, nullptr, 0, H5P_DEFAULT);
    if (len < 0) fail(f, "cannot read the member names of " + group + " (damaged file)");
    std::string name(len, '\0');
    H5Lget_name_by_idx(g.id(), ".", H5_INDEX_NAME, H5_ITER_INC, k, name.data(), len + 1, H5P_DEFAULT);
    names.push_back(name);
  }
  return names;
}

}  // namespace gouge::h5
