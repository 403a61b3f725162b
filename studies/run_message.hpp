// An executed run as one message (record, samples, final particles), for
// sending between MPI ranks (studies/mpi_study.cpp). Encoded as CBOR by the
// caller: CBOR keeps every double bit for bit, NaN included, and the snapshot's
// floats travel as binary, so a run stored from a message equals one stored
// where it ran.
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>

#include "studies/study_runner.hpp"

namespace dca::studies {

nlohmann::json run_to_message(std::size_t index, const ExecutedRun& e);
// The inverse (the index stays in the message: j.at("index")). Throws
// nlohmann::json::exception for a message that is not one.
ExecutedRun run_from_message(const nlohmann::json& j);

}  // namespace dca::studies
