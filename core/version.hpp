// Engine identity for run records and benchmark output. Defined in a generated
// file so that a new commit recompiles one file, not the whole tree.
#pragma once

namespace dca::core {

const char* version();
const char* git_hash();
const char* build_type();

}  // namespace dca::core
