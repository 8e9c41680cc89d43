// The CLI's label-volume reading: the one-block raw NRRD path must give exactly what VTK's
// stock vtkNrrdReader gives (values, type, dimensions, spacing, origin, array name), for
// attached and detached headers, both byte orders and several types; files it does not handle
// (ASCII encoding) go to the stock code; a truncated file is an error, not a crash.
#include <gtest/gtest.h>

#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkPointData.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "biomesh_io.h"

namespace
{
std::string temp_path(const std::string& name)
{
  return ::testing::TempDir() + "biomesh_io_" + name;
}

// A header for a 11 x 7 x 5 volume (x fastest), with the data attached or in `dataFile`.
std::string header(const std::string& type, const std::string& endian, const std::string& encoding,
  const std::string& dataFile = "")
{
  std::string h =
    "NRRD0004\ntype: " + type + "\ndimension: 3\nspace: left-posterior-superior\n" +
    "sizes: 11 7 5\nspace directions: (0.5,0,0) (0,0.75,0) (0,0,2)\nspace origin: (1,-2,3)\n" +
    "kinds: domain domain domain\nendian: " + endian + "\nencoding: " + encoding + "\n";
  if (!dataFile.empty())
    h += "data file: " + dataFile + "\n";
  return h + "\n";
}

template <typename T>
std::vector<T> values()
{
  std::vector<T> v(11 * 7 * 5);
  for (size_t i = 0; i < v.size(); ++i)
    v[i] = T((i * 37 + i / 11) % 120);
  return v;
}

template <typename T>
std::string bytes(const std::vector<T>& v, bool bigEndian)
{
  std::string b(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  if (bigEndian)
    for (size_t i = 0; i < v.size(); ++i)
      std::reverse(b.begin() + long(i * sizeof(T)), b.begin() + long((i + 1) * sizeof(T)));
  return b;
}

void write_file(const std::string& path, const std::string& content)
{
  std::ofstream f(path, std::ios::binary);
  f << content;
}

// Reads `path` with both readers and requires identical images.
void expect_same(const std::string& path)
{
  std::string e1, e2;
  vtkSmartPointer<vtkImageData> fast = biomesh::io::read_label_image(path, e1, true);
  vtkSmartPointer<vtkImageData> stock = biomesh::io::read_label_image(path, e2, false);
  ASSERT_TRUE(fast) << e1;
  ASSERT_TRUE(stock) << e2;
  int d1[3], d2[3];
  fast->GetDimensions(d1);
  stock->GetDimensions(d2);
  for (int k = 0; k < 3; ++k)
  {
    EXPECT_EQ(d1[k], d2[k]);
    EXPECT_EQ(fast->GetSpacing()[k], stock->GetSpacing()[k]);
    EXPECT_EQ(fast->GetOrigin()[k], stock->GetOrigin()[k]);
  }
  vtkDataArray* a = fast->GetPointData()->GetScalars();
  vtkDataArray* b = stock->GetPointData()->GetScalars();
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->GetDataType(), b->GetDataType());
  EXPECT_EQ(
    std::string(a->GetName() ? a->GetName() : ""), std::string(b->GetName() ? b->GetName() : ""));
  ASSERT_EQ(a->GetNumberOfValues(), b->GetNumberOfValues());
  EXPECT_EQ(a->GetNumberOfValues(), 11 * 7 * 5);
  int64_t differ = 0;
  for (vtkIdType i = 0; i < a->GetNumberOfValues(); ++i)
    differ += a->GetVariantValue(i) != b->GetVariantValue(i);
  EXPECT_EQ(differ, 0) << path;
}
} // namespace

TEST(LabelIO, FastRawNrrdEqualsStockReader)
{
  const auto u8 = values<uint8_t>();
  const auto i16 = values<int16_t>();
  const auto u16 = values<uint16_t>();
  const auto i32 = values<int32_t>();
  struct Case
  {
    std::string name, content;
  };
  const std::vector<Case> cases = {
    { "u8.nrrd", header("uint8", "little", "raw") + bytes(u8, false) },
    { "i16le.nrrd", header("short", "little", "raw") + bytes(i16, false) },
    { "i16be.nrrd", header("short", "big", "raw") + bytes(i16, true) },
    { "u16be.nrrd", header("ushort", "big", "raw") + bytes(u16, true) },
    { "i32be.nrrd", header("int", "big", "raw") + bytes(i32, true) },
  };
  for (const Case& c : cases)
  {
    SCOPED_TRACE(c.name);
    write_file(temp_path(c.name), c.content);
    expect_same(temp_path(c.name));
  }
  // Detached header with a relative data file.
  write_file(temp_path("det.raw"), bytes(i16, true));
  write_file(temp_path("det.nhdr"), header("short", "big", "raw", "biomesh_io_det.raw"));
  expect_same(temp_path("det.nhdr"));
  // ASCII encoding: the stock path.
  std::string ascii;
  for (uint8_t v : u8)
    ascii += std::to_string(int(v)) + "\n";
  write_file(temp_path("ascii.nrrd"), header("uint8", "little", "ascii") + ascii);
  expect_same(temp_path("ascii.nrrd"));
  // The values themselves (not only the agreement of the two readers).
  std::string e;
  vtkSmartPointer<vtkImageData> img = biomesh::io::read_label_image(temp_path("i16be.nrrd"), e);
  ASSERT_TRUE(img) << e;
  vtkDataArray* a = img->GetPointData()->GetScalars();
  for (vtkIdType i = 0; i < a->GetNumberOfValues(); ++i)
    ASSERT_EQ(a->GetTuple1(i), double(i16[size_t(i)])) << i;
  EXPECT_DOUBLE_EQ(img->GetSpacing()[1], 0.75);
}

TEST(LabelIO, TruncatedRawNrrdIsAnError)
{
  const auto u8 = values<uint8_t>();
  const std::string full = header("uint8", "little", "raw") + bytes(u8, false);
  write_file(temp_path("short.nrrd"), full.substr(0, full.size() - 100));
  std::string e;
  vtkSmartPointer<vtkImageData> img = biomesh::io::read_label_image(temp_path("short.nrrd"), e);
  EXPECT_FALSE(img);
  EXPECT_NE(e.find("short.nrrd"), std::string::npos) << e;
}

namespace
{
// An INRimage-4 file: the header padded to 256 bytes, then `data`.
std::string inr_file(const std::string& fields, const std::string& data)
{
  std::string h = "#INRIMAGE-4#{\n" + fields;
  const std::string end = "##}\n";
  h.append(256 - (h.size() + end.size()) % 256, '\n');
  return h + end + data;
}
} // namespace

TEST(LabelIO, InrPlainAndGzip)
{
  // 3 x 2 x 2 uint8 and big-endian int16 volumes, plain and gzipped.
  std::string u8;
  for (int i = 0; i < 12; ++i)
    u8.push_back(char(i * 20));
  std::string be16;
  for (int i = 0; i < 12; ++i)
  {
    const int v = 300 * i - 1000;
    be16.push_back(char((v >> 8) & 0xff));
    be16.push_back(char(v & 0xff));
  }
  const std::string geom = "XDIM=3\nYDIM=2\nZDIM=2\nVDIM=1\nVX=0.5\nVY=0.25\nVZ=2\n";
  const std::string a =
    inr_file(geom + "TYPE=unsigned fixed\nPIXSIZE=8 bits\nSCALE=2**0\nCPU=decm\n", u8);
  const std::string b = inr_file(geom + "TYPE=signed fixed\nPIXSIZE=16 bits\nCPU=sun\n", be16);
  for (const auto& [name, content] : { std::make_pair("a.inr", a), std::make_pair("b.inr", b) })
  {
    const std::string plain = temp_path(name);
    std::ofstream(plain, std::ios::binary) << content;
    const std::string gz = plain + ".gz";
    ASSERT_EQ(std::system(("gzip -c '" + plain + "' > '" + gz + "'").c_str()), 0);
    for (const std::string& path : { plain, gz })
    {
      SCOPED_TRACE(path);
      std::string error;
      vtkSmartPointer<vtkImageData> im = biomesh::io::read_label_image(path, error);
      ASSERT_TRUE(im) << error;
      int dims[3];
      im->GetDimensions(dims);
      EXPECT_EQ(dims[0], 3);
      EXPECT_EQ(dims[1], 2);
      EXPECT_EQ(dims[2], 2);
      double sp[3];
      im->GetSpacing(sp);
      EXPECT_DOUBLE_EQ(sp[0], 0.5);
      EXPECT_DOUBLE_EQ(sp[1], 0.25);
      EXPECT_DOUBLE_EQ(sp[2], 2.0);
      vtkDataArray* s = im->GetPointData()->GetScalars();
      ASSERT_TRUE(s);
      for (int i = 0; i < 12; ++i)
        EXPECT_EQ(s->GetComponent(i, 0), name[0] == 'a' ? i * 20 : 300 * i - 1000) << i;
    }
  }
  // Truncated data and a non-INR file are errors with a message.
  const std::string cut = temp_path("cut.inr");
  std::ofstream(cut, std::ios::binary) << a.substr(0, a.size() - 3);
  std::string error;
  EXPECT_FALSE(biomesh::io::read_label_image(cut, error));
  EXPECT_NE(error.find("ends after"), std::string::npos) << error;
  const std::string junk = temp_path("junk.inr");
  std::ofstream(junk, std::ios::binary) << std::string(300, 'x');
  EXPECT_FALSE(biomesh::io::read_label_image(junk, error));
  EXPECT_NE(error.find("INRimage-4"), std::string::npos) << error;
}
