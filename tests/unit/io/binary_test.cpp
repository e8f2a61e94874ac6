// The checkpoint container: exact round trip of every field type, and a clear error (never a
// misread) for every kind of damage: a flipped byte, a cut file, another version, another file.
#include "millsim/io/binary.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <limits>

#include "millsim/core/error.hpp"
#include "millsim/io/files.hpp"
#include "test_folder.hpp"

namespace {

using millsim::Error;
using millsim::Vec3;
using millsim::io::ByteReader;
using millsim::io::ByteWriter;
using millsim::io::read_container_file;
using millsim::io::write_container_file;
using Binary = millsim::io::testing::TestFolder;

std::string sample_payload() {
  ByteWriter w;
  w.name("a");
  w.f64(0.1);
  w.name("b");
  w.f64(-0.0);
  w.name("c");
  w.f64(std::numeric_limits<double>::denorm_min());
  w.name("d");
  w.i64(-1234567890123LL);
  w.name("e");
  w.u64(std::numeric_limits<std::uint64_t>::max());
  w.name("f");
  w.text("scenario = \"x\"\n");
  w.name("g");
  w.vec3(Vec3(1.0 / 3.0, 1e-300, -7.5));
  w.name("h");
  w.boolean(true);
  return w.bytes();
}

std::string expect_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no millsim::Error";
  return {};
}

TEST(ByteReader, ReadsBackEveryValueBitForBit) {
  const std::string bytes = sample_payload();
  ByteReader r(bytes, "test");
  r.name("a");
  EXPECT_EQ(r.f64(), 0.1);
  r.name("b");
  const double minus_zero = r.f64();
  EXPECT_EQ(minus_zero, 0.0);
  EXPECT_TRUE(std::signbit(minus_zero));
  r.name("c");
  EXPECT_EQ(r.f64(), std::numeric_limits<double>::denorm_min());
  r.name("d");
  EXPECT_EQ(r.i64(), -1234567890123LL);
  r.name("e");
  EXPECT_EQ(r.u64(), std::numeric_limits<std::uint64_t>::max());
  r.name("f");
  EXPECT_EQ(r.text(), "scenario = \"x\"\n");
  r.name("g");
  EXPECT_EQ(r.vec3(), Vec3(1.0 / 3.0, 1e-300, -7.5));
  r.name("h");
  EXPECT_TRUE(r.boolean());
  EXPECT_TRUE(r.at_end());
}

TEST(ByteReader, NamesTheFieldItExpectedAndTheOneItFound) {
  const std::string bytes = sample_payload();
  ByteReader r(bytes, "ckpt");
  const std::string msg = expect_error([&] { r.name("velocity"); });
  EXPECT_NE(msg.find("ckpt"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'velocity'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'a'"), std::string::npos) << msg;
}

TEST(ByteReader, RefusesToReadPastTheEnd) {
  const std::string bytes = sample_payload().substr(0, 20);
  ByteReader r(bytes, "ckpt");
  const std::string msg = expect_error([&] {
    r.name("a");
    r.f64();
    r.name("b");
  });
  EXPECT_NE(msg.find("end"), std::string::npos) << msg;
}

TEST(ByteReader, RefusesAnArrayLongerThanTheData) {
  ByteWriter w;
  w.name("list");
  w.u64(1ull << 60);  // a damaged length must not become an allocation
  ByteReader r(w.bytes(), "ckpt");
  const std::string msg =
      expect_error([&] { r.array<double>("list", [](ByteReader& x) { return x.f64(); }); });
  EXPECT_NE(msg.find("'list'"), std::string::npos) << msg;
}

TEST_F(Binary, ContainerRoundTripLeavesNoTempFile) {
  const std::string payload = sample_payload();
  write_container_file(file("c.bin"), 7, payload);
  EXPECT_EQ(read_container_file(file("c.bin"), 7), payload);
  EXPECT_EQ(listing(), std::vector<std::string>{"c.bin"});
  // Replacing it is atomic as well.
  write_container_file(file("c.bin"), 7, "new");
  EXPECT_EQ(read_container_file(file("c.bin"), 7), "new");
  EXPECT_EQ(listing(), std::vector<std::string>{"c.bin"});
}

TEST_F(Binary, EveryFlippedByteIsDetected) {
  const std::string payload = sample_payload();
  write_container_file(file("c.bin"), 1, payload);
  const std::string good = millsim::io::read_file(file("c.bin"));
  for (std::size_t i = 0; i < good.size(); ++i) {
    std::string bad = good;
    bad[i] = static_cast<char>(bad[i] ^ 0x10);
    millsim::io::write_file_atomic(file("bad.bin"), bad);
    EXPECT_THROW(read_container_file(file("bad.bin"), 1), Error) << "byte " << i;
  }
}

TEST_F(Binary, DamageIsNamed) {
  const std::string payload = sample_payload();
  write_container_file(file("c.bin"), 3, payload);
  const std::string good = millsim::io::read_file(file("c.bin"));

  std::string crc = good;
  crc[30] = static_cast<char>(crc[30] ^ 1);
  millsim::io::write_file_atomic(file("crc.bin"), crc);
  EXPECT_NE(expect_error([&] { read_container_file(file("crc.bin"), 3); }).find("CRC-32"),
            std::string::npos);

  millsim::io::write_file_atomic(file("cut.bin"), good.substr(0, good.size() - 5));
  EXPECT_NE(expect_error([&] { read_container_file(file("cut.bin"), 3); }).find("truncated"),
            std::string::npos);

  EXPECT_NE(expect_error([&] { read_container_file(file("c.bin"), 4); }).find("version 3"),
            std::string::npos);

  millsim::io::write_file_atomic(file("other.bin"), "solid cube\nendsolid\n" + good);
  EXPECT_NE(expect_error([&] { read_container_file(file("other.bin"), 3); }).find("not a millsim"),
            std::string::npos);

  EXPECT_THROW(read_container_file(file("missing.bin"), 3), Error);
}

TEST_F(Binary, AnUnwritableFolderIsAClearError) {
  const std::string msg = expect_error(
      [&] { write_container_file(file("no_such_folder") / "c.bin", 1, sample_payload()); });
  EXPECT_NE(msg.find("cannot write the checkpoint"), std::string::npos) << msg;
  EXPECT_NE(msg.find("No such file"), std::string::npos) << msg;
}

}  // namespace
