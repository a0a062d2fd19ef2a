// The check every tool makes before it starts work: no output is an input (however the path
// is spelled: ./x.h5, $PWD/x.h5, a/../x.h5, a hard or symbolic link), no two outputs of one
// command are the same file (derived names such as OUT.xdmf and OUT.restart.h5 included), an
// output that exists is a regular file, and every output's directory exists and is writable;
// an input that exists is a regular file too (a fifo would block the reader).
// Frontend::main runs it on the files the schema declares (ConfigSchema::add_input,
// add_output) before the tool's body; a tool can run it again on names it learns later.
//
// A tool declares its files once, where it registers its keys:
//   s.add_input("in", &in, "input checkpoint (HDF5)");
//   s.add_output("out", &out, "output checkpoint (HDF5)", [&](const std::string& p) {
//     std::vector<DerivedOutput> d = xdmf_sidecar_of(p);              // OUT.xdmf
//     if (output.checkpoint_every > 0) d.push_back({restart_path(p)});  // OUT.restart.h5
//     d.push_back({stem + ".stick[0-9][0-9].h5", true});               // a numbered family
//     return d;
//   });
//   s.add_output("series", &series_path, "time series (HDF5)");
// and Invocation::check_files({{"--probe", late_path}}) checks a name known only later.
#pragma once
#include <string>
#include <vector>

#include "config/schema.hpp"

namespace gouge {

// One file a command reads or writes; `option` names it in errors ("--out", "--out (sidecar)").
struct FileUse {
  std::string option;
  std::string path;
  bool pattern = false;    // path's file name is an fnmatch(3) pattern (a numbered family)
  bool companion = false;  // an input's sidecar: protected like it, but not read
};

// Throws UsageError (exit status 2) with one line naming the file and the problem.
void check_file_uses(const std::vector<FileUse>& inputs, const std::vector<FileUse>& outputs);

// Throws UsageError when a file of `a` is also one of `b`, however either is spelled (two
// roles of one command that must not be played by the same file); `why` ends the message.
void check_distinct_files(const std::vector<FileUse>& a, const std::vector<FileUse>& b, const std::string& why);

// The inputs and outputs (with their derived names) the schema declares, empty values left out.
void declared_file_uses(const ConfigSchema& schema, std::vector<FileUse>& inputs, std::vector<FileUse>& outputs);

// The derived output of every checkpoint and network file: its XDMF sidecar (FILE.xdmf). Pass
// it to ConfigSchema::add_output.
std::vector<DerivedOutput> xdmf_sidecar_of(const std::string& path);

}  // namespace gouge
