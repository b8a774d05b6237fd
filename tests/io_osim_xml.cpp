// The .osim element reader alone (src/io/osim/xml.cpp): elements' labels and XML paths, socket
// names' last components, trimmed text, numbers and the DataErrors naming the file and the path,
// on small documents parsed here.
#include "io/osim/xml.hpp"

#include <bsolid/errors.hpp>

#include <gtest/gtest.h>

#include <string>

using namespace bsolid;
using namespace bsolid::io::osim;

namespace {

struct Doc {
  tinyxml2::XMLDocument doc;
  explicit Doc(const char* xml) { EXPECT_EQ(doc.Parse(xml), tinyxml2::XML_SUCCESS); }
  const XMLElement* root() const { return doc.RootElement(); }
};

// The DataError `f` throws, its file, path and reason.
template <class F>
DataError error_of(F f) {
  try {
    f();
  } catch (const DataError& e) {
    return e;
  }
  ADD_FAILURE() << "no DataError";
  return DataError("", "", "");
}

TEST(IoOsimXml, LabelsPathsAndNames) {
  Doc d(R"(<Set><Body name="tibia"/><objects/></Set>)");
  const XMLElement* body = d.root()->FirstChildElement("Body");
  const XMLElement* objects = d.root()->FirstChildElement("objects");
  EXPECT_EQ(label(body), "Body[tibia]");
  EXPECT_EQ(label(objects), "objects");
  EXPECT_EQ(below("", body), "Body[tibia]");
  EXPECT_EQ(below("BodySet", body), "BodySet/Body[tibia]");
  EXPECT_EQ(name_of(body), "tibia");
  EXPECT_EQ(name_of(objects), "");
  EXPECT_EQ(last_component("/jointset/knee_r/knee_angle_r"), "knee_angle_r");
  EXPECT_EQ(last_component("knee_angle_r"), "knee_angle_r");
  EXPECT_EQ(last_component("/a/"), "");
}

TEST(IoOsimXml, TextAndNumbers) {
  Doc d(R"(<J><t>
    padded text	</t><e/><one> 2.5 </one><v>1 -2e-3  4</v><mass>7</mass></J>)");
  const Reader r{"m.osim"};
  EXPECT_EQ(r.text(d.root()->FirstChildElement("t")), "padded text");
  EXPECT_EQ(r.text(d.root()->FirstChildElement("e")), "");
  EXPECT_TRUE(r.numbers(d.root()->FirstChildElement("e"), "J/e").empty());
  EXPECT_EQ(r.number(d.root(), "one", "J"), 2.5);
  EXPECT_EQ(r.number_or(d.root(), "mass", "J", 0), 7);
  EXPECT_EQ(r.number_or(d.root(), "absent", "J", -1), -1);
  const Vector v = r.vec3(d.root(), "v", "J");
  EXPECT_EQ(v, Vector(1, -2e-3, 4));
  EXPECT_EQ(r.numbers(d.root()->FirstChildElement("v"), "J/v", 3).size(), 3u);
}

TEST(IoOsimXml, FailuresNameTheFileAndThePath) {
  Doc d(R"(<J><bad>1 x2</bad><inf>1e999</inf><nan>nan</nan><two>1 2</two></J>)");
  const Reader r{"m.osim"};
  DataError e = error_of([&] { r.need(d.root(), "axis", "J[k]"); });
  EXPECT_EQ(e.file(), "m.osim");
  EXPECT_EQ(e.json_path(), "J[k]");
  EXPECT_EQ(e.reason(), "expected a <axis> element");
  e = error_of([&] { r.numbers(d.root()->FirstChildElement("bad"), "J/bad"); });
  EXPECT_EQ(e.json_path(), "J/bad");
  EXPECT_EQ(e.reason(), "'x2' is not a finite number");
  EXPECT_EQ(error_of([&] { r.number(d.root(), "inf", "J"); }).reason(),
            "'1e999' is not a finite number");
  EXPECT_EQ(error_of([&] { r.number(d.root(), "nan", "J"); }).json_path(), "J/nan");
  e = error_of([&] { r.vec3(d.root(), "two", "J"); });
  EXPECT_EQ(e.json_path(), "J/two");
  EXPECT_EQ(e.reason(), "expected 3 numbers, found 2");
  EXPECT_EQ(error_of([&] { r.fail("", "why"); }).what(), std::string("m.osim: why"));
}

}  // namespace
