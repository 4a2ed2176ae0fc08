// The paper's four tables of captured key positions (design §8): ../shared/data/paper_tables/ when
// it is beside the repository, else the copy in data/paper_tables/ (DQM_SHARED_DIR says which).
#pragma once

#include <string>

namespace dqm::testing {

/// Path of one table, e.g. paperTable("table_3_1_planar.csv").
inline std::string paperTable(const std::string& name) { return std::string(DQM_SHARED_DIR) + "/data/paper_tables/" + name; }

}  // namespace dqm::testing
