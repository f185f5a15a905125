#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "planner/pddl/lexer.h"
#include "planner/pddl/sexpr.h"

namespace sextant::planner::pddl {
namespace {

TEST(PddlLexer, TokensCarryLineAndColumnAndAreLowerCase) {
  Lexer lexer("(Define ; comment (\n  ?X\t-Type)", "f");
  std::vector<std::string> seen;
  for (;;) {
    absl::StatusOr<Token> t = lexer.Next();
    ASSERT_TRUE(t.ok()) << t.status();
    if (t->kind == TokenKind::kEnd) break;
    seen.push_back(absl::StrCat(t->kind == TokenKind::kSymbol ? t->text : t->kind == TokenKind::kOpen ? "(" : ")",
                                "@", t->loc.line, ":", t->loc.col));
  }
  EXPECT_THAT(seen, ::testing::ElementsAre("(@1:1", "define@1:2", "?x@2:3", "-type@2:6", ")@2:11"));
}

TEST(PddlSExpr, ReadsNestedListsAndRejectsTrailingText) {
  absl::StatusOr<SExpr> e = ReadSExpr("(a (b c) ())", "f");
  ASSERT_TRUE(e.ok()) << e.status();
  ASSERT_EQ(e->items.size(), 3u);
  EXPECT_TRUE(e->items[1].HasHead("b"));
  EXPECT_TRUE(e->items[2].is_list);
  EXPECT_EQ(e->ToString(), "(a (b c) ())");
  EXPECT_EQ(ReadSExpr("(a) b", "f").status().message(),
            "f:1:5: syntax error: unexpected text after the end of the definition");
  EXPECT_EQ(ReadSExpr(")", "f").status().message(), "f:1:1: syntax error: unexpected ')'");
  EXPECT_EQ(ReadSExpr("(a\n (b", "f").status().message(), "f:2:2: syntax error: '(' is never closed");
}

TEST(PddlSExpr, DepthIsBounded) {
  std::string deep(100000, '(');
  absl::StatusOr<SExpr> e = ReadSExpr(deep, "f");
  ASSERT_FALSE(e.ok());
  EXPECT_THAT(std::string(e.status().message()), ::testing::HasSubstr("nesting deeper than 64 levels"));
  std::string ok = std::string(kMaxDepth, '(') + std::string(kMaxDepth, ')');
  EXPECT_TRUE(ReadSExpr(ok, "f").ok());
}

}  // namespace
}  // namespace sextant::planner::pddl
