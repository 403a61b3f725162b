// How dca study shows a study on the terminal: the live progress line (one
// line rewritten in place on a terminal, one every 10 s in a log) and the
// summary table's columns.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "core/run_result.hpp"
#include "studies/study.hpp"
#include "studies/study_runner.hpp"

namespace dca::cli {

// "42 s", "3.5 min", "2.1 h".
std::string minutes(double s);
// With `db`, first "[study NAME] N runs planned, database DB" (the runner
// reports once the plan is made, before any run).
studies::StudyProgressFn study_progress(const std::string& name, bool enabled,
                                        const std::string& db = "");
// After a study: ends the live line on a terminal.
void end_progress_line(bool enabled);
// After a study that ran: that, and "[study NAME] how the runs ran".
void study_finished(const studies::StudyOutcome& o, bool enabled);
// A run's point with the last part of each key: "alpha1=0.0002 speed=0.02".
std::string point_text(const nlohmann::json& point);
// The quantity a scene's probe measures ("gamma 0.2357 N/m"); empty if none.
std::string headline(const core::RunResult& r);

}  // namespace dca::cli
