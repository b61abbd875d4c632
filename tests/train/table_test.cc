#include "propsense/train/table.h"

#include <gtest/gtest.h>

#include "propsense/train/error.h"

namespace propsense::train {
namespace {

TEST(Table, ColumnsAreAddressedByName) {
  Table t({"u_mps", "r_n"}, (Eigen::MatrixXd(2, 2) << 1, 10, 2, 20).finished());
  EXPECT_EQ(t.num_rows(), 2);
  EXPECT_DOUBLE_EQ(t.Column("r_n")(1), 20.0);
  t.MutableColumn("u_mps")(0) = 5.0;
  EXPECT_DOUBLE_EQ(t.numeric()(0, 0), 5.0);
}

TEST(Table, UnknownColumnErrorListsKnownColumns) {
  Table t({"u_mps", "r_n"}, Eigen::MatrixXd::Zero(1, 2));
  t.set_source("towing.csv");
  try {
    t.Column("speed");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "towing.csv: no column 'speed' (columns: u_mps, r_n)");
  }
}

TEST(Table, AddColumnRejectsDuplicateAndWrongLength) {
  Table t({"a"}, Eigen::MatrixXd::Zero(3, 1));
  EXPECT_THROW(t.AddColumn("a", Eigen::VectorXd::Zero(3)), InputError);
  EXPECT_THROW(t.AddColumn("b", Eigen::VectorXd::Zero(2)), InputError);
  t.AddColumn("b", Eigen::VectorXd::Ones(3));
  t.AddTextColumn("split", {"train", "validation", "test"});
  EXPECT_EQ(t.column_names().size(), 3u);
  EXPECT_THROW(t.Column("split"), InputError);
  EXPECT_THROW(t.TextColumn("b"), InputError);
}

TEST(Table, SelectRowsKeepsTextAndOrder) {
  Table t({"a"}, (Eigen::MatrixXd(3, 1) << 1, 2, 3).finished());
  t.AddTextColumn("split", {"train", "validation", "test"});
  const Table s = t.SelectRows({2, 0});
  EXPECT_EQ(s.num_rows(), 2);
  EXPECT_DOUBLE_EQ(s.Column("a")(0), 3.0);
  EXPECT_EQ(s.TextColumn("split")[1], "train");
  EXPECT_THROW(t.SelectRows({3}), InputError);
}

}  // namespace
}  // namespace propsense::train
