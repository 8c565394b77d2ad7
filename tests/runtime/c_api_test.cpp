// The C API over the same executive: loading, errors, observe/next agree with the C++ API.
#include <gtest/gtest.h>

#include <cstdio>

#include "rsc/executive.hpp"
#include "rsc_runtime.h"
#include "sample_game.hpp"

namespace {

std::string write_file(const std::string& name, const std::string& bytes) {
  const std::string path = ::testing::TempDir() + name;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return {};
  std::fwrite(bytes.data(), 1, bytes.size(), f);
  std::fclose(f);
  return path;
}

TEST(CApi, LoadObserveNextAgreesWithCpp) {
  const rsc::rt::StrategyTable t = rsc::rt::sample::make_table();
  const std::string path = write_file("capi.rstrat", rsc::rt::write_table(t));
  rsc_error* err = nullptr;
  rsc_table* ct = rsc_table_load(path.c_str(), &err);
  ASSERT_NE(ct, nullptr) << (err ? rsc_error_message(err) : "");
  EXPECT_EQ(err, nullptr);
  EXPECT_STREQ(rsc_table_scene(ct), "sample");
  EXPECT_EQ(rsc_table_num_objects(ct), 2u);
  EXPECT_EQ(rsc_table_num_rows(ct), t.rows.size());
  EXPECT_STREQ(rsc_table_object_name(ct, 1), "b");
  EXPECT_EQ(rsc_table_object_name(ct, 2), nullptr);
  EXPECT_EQ(rsc_table_winning(ct), 1);
  EXPECT_EQ(rsc_table_value(ct), t.value);

  rsc_exec* ex = rsc_exec_create(ct, &err);
  ASSERT_NE(ex, nullptr);
  rsc_table_free(ct);  // the executive keeps the table alive
  rsc::rt::Executive cpp(t);
  rsc::rt::AbstractState truth = t.states[t.initial_state];
  {  // no decision before an observation, in C and C++ alike
    rsc_decision d = RSC_DECISION_INIT;
    ASSERT_EQ(rsc_exec_next(ex, &d), RSC_OK);
    EXPECT_EQ(d.status, RSC_STATUS_NOT_OBSERVED);
    EXPECT_EQ(cpp.next().status, rsc::rt::DecisionStatus::NotObserved);
    std::vector<int32_t> locs(truth.loc.begin(), truth.loc.end());
    rsc_ee ee{static_cast<int32_t>(truth.ee.kind), truth.ee.object, truth.ee.grasp, truth.ee.location};
    ASSERT_EQ(rsc_exec_observe_symbolic(ex, locs.data(), locs.size(), &ee, &err), RSC_OK);
    ASSERT_TRUE(cpp.observe_state(truth).ok);
  }
  for (int stepn = 0; stepn < 20; ++stepn) {
    rsc_decision d = RSC_DECISION_INIT;
    ASSERT_EQ(rsc_exec_next(ex, &d), RSC_OK);
    rsc::rt::Decision dc = cpp.next();
    ASSERT_EQ(d.status, static_cast<int>(dc.status));
    if (d.status == RSC_STATUS_DONE) {
      EXPECT_STREQ(rsc_status_string(d.status), "done");
      rsc_exec_free(ex);
      return;
    }
    ASSERT_EQ(d.status, RSC_STATUS_OK) << d.reason;
    EXPECT_EQ(d.row, dc.row);
    EXPECT_EQ(d.path, dc.path);
    EXPECT_EQ(d.value, dc.value);
    EXPECT_STREQ(d.name, dc.name.c_str());
    EXPECT_STREQ(d.reason, "");
    truth = *cpp.apply(truth, dc.action);
    std::vector<int32_t> locs(truth.loc.begin(), truth.loc.end());
    rsc_ee ee{static_cast<int32_t>(truth.ee.kind), truth.ee.object, truth.ee.grasp, truth.ee.location};
    ASSERT_EQ(rsc_exec_observe_symbolic(ex, locs.data(), locs.size(), &ee, &err), RSC_OK);
    ASSERT_TRUE(cpp.observe_state(truth).ok);
    EXPECT_EQ(rsc_exec_human_moves(ex), 0u);
  }
  rsc_exec_free(ex);
  FAIL() << "not done";
}

TEST(CApi, ErrorsAreCodesAndMessages) {
  rsc_error* err = nullptr;
  EXPECT_EQ(rsc_table_load("/nonexistent/x.rstrat", &err), nullptr);
  ASSERT_NE(err, nullptr);
  EXPECT_EQ(rsc_error_code(err), RSC_ERR_IO);
  EXPECT_NE(std::string(rsc_error_message(err)).find("nonexistent"), std::string::npos);
  rsc_error_free(err);

  std::string bytes = rsc::rt::write_table(rsc::rt::sample::make_table());
  bytes[bytes.size() / 2] ^= 0x5A;
  EXPECT_EQ(rsc_table_load_bytes(bytes.data(), bytes.size(), &err), nullptr);
  EXPECT_EQ(rsc_error_code(err), RSC_ERR_BAD_CHECKSUM);
  EXPECT_STREQ(rsc_error_string(rsc_error_code(err)), "bad checksum");
  rsc_error_free(err);
  EXPECT_EQ(rsc_table_load_bytes(nullptr, 10, nullptr), nullptr);  // no error object wanted
  EXPECT_EQ(rsc_table_load(nullptr, &err), nullptr);
  EXPECT_EQ(rsc_error_code(err), RSC_ERR_INVALID_ARGUMENT);
  rsc_error_free(err);

  const std::string good = rsc::rt::write_table(rsc::rt::sample::make_table());
  rsc_table* t = rsc_table_load_bytes(good.data(), good.size(), &err);
  ASSERT_NE(t, nullptr);
  rsc_exec* ex = rsc_exec_create(t, nullptr);
  int32_t bad[2] = {0, 0};  // two objects at l0
  rsc_ee home{RSC_EE_HOME, 0, 0, 0};
  EXPECT_EQ(rsc_exec_observe_symbolic(ex, bad, 2, &home, &err), RSC_ERR_BAD_OBSERVATION);
  EXPECT_NE(std::string(rsc_error_message(err)).find("two objects"), std::string::npos);
  rsc_error_free(err);
  rsc_ee weird{9, 0, 0, 0};
  EXPECT_EQ(rsc_exec_observe_symbolic(ex, bad, 2, &weird, nullptr), RSC_ERR_BAD_OBSERVATION);
  EXPECT_EQ(rsc_exec_observe_symbolic(nullptr, bad, 2, &home, nullptr), RSC_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(rsc_exec_next(ex, nullptr), RSC_ERR_INVALID_ARGUMENT);
  double poses[14] = {0.5, 0, 0, 0, 0, 0, 1, 0.2, -0.4, 0, 0, 0, 0, 1};
  double q[2] = {0, 0};
  EXPECT_EQ(rsc_exec_observe_continuous(ex, poses, 2, q, 2, -1, -1, nullptr), RSC_OK);
  // wrong sizes are invalid arguments (100), as documented; refused values are 101
  EXPECT_EQ(rsc_exec_observe_continuous(ex, poses, 2, q, 1, -1, -1, nullptr), RSC_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(rsc_exec_observe_continuous(ex, poses, 1, q, 2, -1, -1, nullptr), RSC_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(rsc_exec_observe_symbolic(ex, bad, 1, &home, nullptr), RSC_ERR_INVALID_ARGUMENT);
  rsc_decision d = RSC_DECISION_INIT;
  EXPECT_EQ(rsc_exec_next(ex, &d), RSC_OK);
  EXPECT_EQ(d.status, RSC_STATUS_OK);
  EXPECT_EQ(rsc_table_path_waypoint(t, d.path, 0) != nullptr, d.path >= 0);
  EXPECT_EQ(rsc_table_path_waypoint(t, -1, 0), nullptr);
  EXPECT_EQ(rsc_exec_action_done(ex), 1);
  EXPECT_EQ(rsc_exec_action_done(ex), 0);
  rsc_exec_free(ex);
  rsc_table_free(t);
  rsc_exec_free(nullptr);
  rsc_table_free(nullptr);
  rsc_error_free(nullptr);
}

}  // namespace
