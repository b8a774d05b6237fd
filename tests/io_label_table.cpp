// Label tables (src/io/label_table.cpp): the four forms read to the same table, colours to [0, 1]
// exactly (value / 255), and a bad entry names its file and line (or JSON path).
#include <bsolid/errors.hpp>
#include <bsolid/io/label_table.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace fs = std::filesystem;
using namespace bsolid;

namespace {

fs::path write(const std::string& name, const std::string& text) {
  const fs::path d = fs::path(BSOLID_TEST_TMP) / "label_table";
  fs::create_directories(d);
  std::ofstream(d / name, std::ios::binary) << text;
  return d / name;
}

// The table every form below describes: two muscles, one with a space in its name.
void expect_muscles(const io::LabelTable& t, bool coloured = true) {
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t.at(0).name, "Background");
  EXPECT_EQ(t.at(86).name, "autochthon left");
  EXPECT_EQ(t.at(88).name, "iliopsoas_left");
  if (!coloured) return;
  ASSERT_TRUE(t.at(86).color.has_value());
  // Exactly the quotient: the table's 0-255 integers are the data.
  EXPECT_EQ(*t.at(86).color, (std::array<double, 3>{230 / 255.0, 120 / 255.0, 0.0}));
  EXPECT_EQ(*t.at(88).color, (std::array<double, 3>{1.0, 1.0, 51 / 255.0}));
}

void expect_error(const fs::path& p, const std::string& words) {
  try {
    io::read_label_table(p);
    ADD_FAILURE() << "no error for " << p;
  } catch (const DataError& e) {
    EXPECT_EQ(e.file(), p.string());
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(LabelTable, SlicerColourTable) {
  expect_muscles(io::read_label_table(write("slicer.ctbl",
                                            "# Color table file from 3D Slicer\n"
                                            "# 3 values\n"
                                            "0 Background 0 0 0 0\n"
                                            "86 autochthon left 230 120 0 255\n"
                                            "\n"
                                            "88 iliopsoas_left 255 255 51 255\r\n")));
}

TEST(LabelTable, ItkSnapLabelDescription) {
  expect_muscles(
      io::read_label_table(write("itksnap.txt",
                                 "################################################\n"
                                 "# ITK-SnAP Label Description File\n"
                                 "#    IDX   -R-  -G-  -B-  -A--  VIS MSH  LABEL\n"
                                 "    0     0    0    0        0  0  0    \"Background\"\n"
                                 "   86   230  120    0        1  1  1    \"autochthon left\"\n"
                                 "   88   255  255   51      0.5  1  1    \"iliopsoas_left\"\n")));
}

TEST(LabelTable, CsvWithAndWithoutHeader) {
  expect_muscles(io::read_label_table(write("plain.csv",
                                            "0,Background,0,0,0\n"
                                            "86,\"autochthon left\",230,120,0\n"
                                            "88,iliopsoas_left,255,255,51\n")));
  // A header puts the columns in any order (3D Slicer's own CSV colour tables have one).
  expect_muscles(io::read_label_table(write("header.csv",
                                            "LabelValue,Color_R,Color_G,Color_B,Name\n"
                                            "0,0,0,0,Background\n"
                                            "86,230,120,0,autochthon left\n"
                                            "88,255,255,51,iliopsoas_left\n")));
  // Names only.
  expect_muscles(io::read_label_table(write("names.csv",
                                            "index,name\n0,Background\n86,autochthon left\n"
                                            "88,iliopsoas_left\n")),
                 false);
}

TEST(LabelTable, Json) {
  expect_muscles(io::read_label_table(write("names.json", R"({"0": "Background",
        "86": {"name": "autochthon left", "color": [230, 120, 0]},
        "88": {"name": "iliopsoas_left", "color": [255, 255, 51]}})")));
}

TEST(LabelTable, BadEntriesNameTheLine) {
  expect_error(write("empty.txt", "# only comments\n\n"), "no label in the table");
  // White space of any kind is no entry (a form feed alone once crashed the reader: fuzz_labels).
  expect_error(write("formfeed.ctbl", "\f"), "no label in the table");
  expect_error(write("vtab.txt", "\v\n \f \n"), "no label in the table");
  expect_error(write("index.txt", "0 Background 0 0 0 0\nmuscle 3 0 0 0 255\n"),
               "line 2: expected a label index (a whole number) first, got \"muscle\"");
  expect_error(write("twice.txt", "1 a 0 0 0 255\n2 b 0 0 0 255\n1 c 0 0 0 255\n"),
               "line 3: label 1 is given twice (also on line 1)");
  expect_error(write("range.txt", "1 a 0 300 0 255\n"), "line 1: colour component 300 is outside");
  expect_error(write("short.txt", "1 a 0 0\n"), "line 1: expected \"index name r g b a\"");
  expect_error(write("noname.txt", "1 0 0 0 255\n"), "line 1: label 1 has no name");
  expect_error(write("quote.txt", "1 0 0 0 1 1 1 \"open\n"), "line 1: a quoted name has no");
  expect_error(write("itk.txt", "1 0 0 0 \"a\"\n"), "line 1: an ITK-SNAP label line has 8 fields");
  expect_error(write("bad.csv", "1,a,0,0,x\n"), "line 1: colour component \"x\" is not a number");
  expect_error(write("header.csv", "colour,what\n1,a\n"), "line 1: the header names no index");
  expect_error(write("csvname.csv", "4,,1,2,3\n"), "line 1: label 4 has an empty name");
  expect_error(write("noindex.csv", "index,name\nx,a\n"), "line 2: expected a label index");
  expect_error(write("array.json", "[1, 2]"), "expected an object of label index to name");
  expect_error(write("key.json", R"({"soleus": "x"})"), "a label index is a whole number");
  expect_error(write("colour.json", R"({"1": {"name": "a", "color": [0, 256, 0]}})"),
               "at /1/color/1: a colour component is in 0-255");
  expect_error(write("value.json", R"({"1": 3})"), "at /1: expected a name or");
  EXPECT_THROW(io::read_label_table(fs::path(BSOLID_TEST_TMP) / "label_table" / "none.txt"),
               DataError);
}

TEST(LabelTable, NamePatterns) {
  EXPECT_TRUE(io::name_matches("inferior_vena_cava", "*vena*"));
  EXPECT_TRUE(io::name_matches("Vertebrae_L5", "vertebrae_*"));  // any case
  EXPECT_TRUE(io::name_matches("rib_left_1", "rib_?eft_*"));
  EXPECT_TRUE(io::name_matches("a", "*"));
  EXPECT_TRUE(io::name_matches("aXbXc", "a*b*c"));
  EXPECT_FALSE(io::name_matches("autochthon_left", "*right"));
  EXPECT_FALSE(io::name_matches("iliopsoas", "iliopsoas_*"));
  EXPECT_FALSE(io::name_matches("abc", "a?"));
  EXPECT_FALSE(io::name_matches("", "?"));
}
