// Output writers: VTU/PVD structure, PNG maps read back with libpng, the bitmap font, and the
// atomic file writer.
#include "ehm/core/error.hpp"
#include "ehm/core/field_store.hpp"
#include "ehm/geom/lattice.hpp"
#include "ehm/io/atomic_file.hpp"
#include "ehm/io/checkpoint.hpp"
#include "ehm/io/checkpoint_pieces.hpp"
#include "ehm/io/csv_log.hpp"
#include "ehm/io/png_writer.hpp"
#include "ehm/io/vtu_writer.hpp"
#include "ehm/sim/frame_writer.hpp"

#include <gtest/gtest.h>
#include <png.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

// A fresh folder per test, removed afterwards, so tests can run in parallel and leave nothing.
class IoTest : public ::testing::Test {
protected:
    void SetUp() override {
        const auto *info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = fs::temp_directory_path() /
               ("ehm_test_io_" + std::to_string(::getpid()) + "_" + info->name());
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override {
        std::error_code ignored;
        fs::remove_all(dir_, ignored);
    }
    [[nodiscard]] const fs::path &dir() const { return dir_; }

private:
    fs::path dir_;
};

std::string read_all(const fs::path &path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

std::vector<fs::path> temp_files_in(const fs::path &dir) {
    std::vector<fs::path> found;
    for (const auto &entry : fs::directory_iterator(dir)) {
        if (entry.path().filename().string().find(".tmp-") != std::string::npos) {
            found.push_back(entry.path());
        }
    }
    return found;
}

template <typename T> T read_le(const std::string &bytes, std::size_t offset) {
    T value{};
    std::memcpy(&value, bytes.data() + offset, sizeof(T)); // the test host is little-endian
    return value;
}

} // namespace

TEST_F(IoTest, VtuHasHeaderArraysAndAppendedBlockOfExpectedSize) {
    const std::vector<std::array<double, 3>> points{
        {0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, {0.0, 2.0, 0.0}};
    const std::vector<double> pressure{10.0, 20.0, 30.0}, velocity{1, 2, 0, 3, 4, 0, 5, 6, 0};
    const std::vector<ehm::io::PointArray> arrays{
        {"pressure_Pa", 1, pressure},
        {"velocity_m_s", 3, velocity},
    };
    const fs::path path = dir() / "frame.vtu";
    ehm::io::write_vtu(path, points, arrays);

    const std::string text = read_all(path);
    EXPECT_EQ(text.rfind("<?xml", 0), 0U);
    EXPECT_NE(text.find("NumberOfPoints=\"3\""), std::string::npos);
    EXPECT_NE(text.find("NumberOfCells=\"3\""), std::string::npos);
    EXPECT_NE(text.find("header_type=\"UInt64\""), std::string::npos);
    EXPECT_NE(text.find("Name=\"pressure_Pa\""), std::string::npos);
    EXPECT_NE(text.find("Name=\"velocity_m_s\" NumberOfComponents=\"3\""), std::string::npos);

    const std::string open_tag = "<AppendedData encoding=\"raw\">";
    const std::size_t tag = text.find(open_tag);
    ASSERT_NE(tag, std::string::npos);
    const std::size_t start = text.find('_', tag + open_tag.size()) + 1;
    const std::size_t end = text.rfind("\n  </AppendedData>");
    ASSERT_LT(start, end);

    // Each array: an 8-byte UInt64 byte count, then its data.
    const std::size_t expected = (8 + 3 * 8)       // pressure
                                 + (8 + 9 * 8)     // velocity
                                 + (8 + 9 * 8)     // points
                                 + 2 * (8 + 3 * 8) // connectivity, offsets (Int64)
                                 + (8 + 3);        // types (UInt8)
    EXPECT_EQ(end - start, expected);

    // The first array in the block is the pressure, at offset 0.
    const std::string block = text.substr(start, end - start);
    EXPECT_EQ(read_le<std::uint64_t>(block, 0), 24U);
    EXPECT_EQ(read_le<double>(block, 8), 10.0);
    EXPECT_EQ(read_le<double>(block, 24), 30.0);
    EXPECT_TRUE(temp_files_in(dir()).empty());
}

TEST_F(IoTest, VtuRejectsArrayOfWrongSize) {
    const std::vector<std::array<double, 3>> points{{0, 0, 0}, {1, 0, 0}};
    const std::vector<double> one{1.0};
    const std::vector<ehm::io::PointArray> arrays{{"bad", 1, one}};
    EXPECT_THROW(ehm::io::write_vtu(dir() / "bad.vtu", points, arrays), std::invalid_argument);
    EXPECT_FALSE(fs::exists(dir() / "bad.vtu"));
}

TEST_F(IoTest, PvdListsEveryFrame) {
    const std::vector<ehm::io::PvdEntry> entries{{0.0, "frames/f_0000.vtu"},
                                                 {86400.0, "frames/f_0001.vtu"}};
    const fs::path path = dir() / "run.pvd";
    ehm::io::write_pvd(path, entries);
    const std::string text = read_all(path);
    EXPECT_EQ(text.rfind("<?xml", 0), 0U);
    EXPECT_NE(text.find("type=\"Collection\""), std::string::npos);
    EXPECT_NE(text.find("timestep=\"0\" group=\"\" part=\"0\" file=\"frames/f_0000.vtu\""),
              std::string::npos);
    EXPECT_NE(text.find("timestep=\"86400\""), std::string::npos);
}

// A steady result shares the initial state's time: its entry is named, and the name survives
// the checkpoint text of the frame list.
TEST_F(IoTest, PvdNamesTheSteadyFrameAndKeepsTheMarkThroughACheckpoint) {
    const fs::path path = dir() / "steady.pvd";
    ehm::FrameList frames(path);
    frames.add(0.0, "fields/frame_000000.vtu");
    frames.add(0.0, "fields/frame_000001.vtu", true);
    const std::string text = read_all(path);
    EXPECT_NE(text.find("file=\"fields/frame_000001.vtu\" name=\"steady\"/>"), std::string::npos)
        << text;
    EXPECT_EQ(text.find("name="), text.rfind("name=")) << text; // the initial state has none
    EXPECT_NE(text.find("<!-- the steady state"), std::string::npos) << text;
    ehm::FrameList restored(dir() / "restored.pvd");
    restored.restore(frames.text());
    EXPECT_EQ(restored.text(), frames.text());
    EXPECT_EQ(read_all(dir() / "restored.pvd"), text);
}

TEST_F(IoTest, PngMapHasComputedSizeAndBottomLeftIsMinimumColour) {
    ehm::io::GridImage grid;
    grid.nx = 20;
    grid.ny = 10;
    grid.title = "ramp (Pa)";
    grid.values.resize(200);
    for (int j = 0; j < grid.ny; ++j) {
        for (int i = 0; i < grid.nx; ++i)
            grid.values[j * grid.nx + i] = i + 20.0 * j;
    }
    grid.values[9 * 20 + 10] = std::numeric_limits<double>::quiet_NaN(); // top row, middle
    const fs::path path = dir() / "map.png";
    ehm::io::write_png_map(path, grid, 800);

    png_image png{};
    png.version = PNG_IMAGE_VERSION;
    ASSERT_NE(png_image_begin_read_from_file(&png, path.c_str()), 0) << png.message;
    png.format = PNG_FORMAT_RGB;
    std::vector<unsigned char> rgb(PNG_IMAGE_SIZE(png));
    ASSERT_NE(png_image_finish_read(&png, nullptr, rgb.data(), 0, nullptr), 0) << png.message;

    // Layout for target_width 800: 40 px per cell -> an 800 x 400 map; font dots of 2 px
    // (12 px per character, 14 px tall); margin 12. The map starts at x = 12,
    // y = 12 + 14 + 24 = 50. The bar starts at 12 + 800 + 36 = 848, is 20 wide, and its labels
    // ("0", "49.8", "99.5", "149", "199": 4 characters) start at 848 + 20 + 4 + 4 = 876, so
    // width = 876 + 4 * 12 + 12 = 936 and height = 50 + 400 + 7 + 12 + 1 = 470.
    EXPECT_EQ(png.width, 936U);
    EXPECT_EQ(png.height, 470U);

    auto pixel = [&](int x, int y) {
        const std::size_t k = 3 * (static_cast<std::size_t>(y) * png.width + x);
        return std::array<int, 3>{rgb[k], rgb[k + 1], rgb[k + 2]};
    };
    const int map_x = 12, map_y = 50, cell = 40;
    // Grid row 0 is at the bottom of the picture: cell (0, 0) holds the minimum.
    EXPECT_EQ(pixel(map_x + cell / 2, map_y + 400 - cell / 2), (std::array<int, 3>{68, 1, 84}));
    // Cell (19, 9), top right, holds the maximum (viridis yellow).
    EXPECT_EQ(pixel(map_x + 800 - cell / 2, map_y + cell / 2), (std::array<int, 3>{253, 231, 37}));
    // The NaN cell (10, 9) is grey.
    EXPECT_EQ(pixel(map_x + 10 * cell + cell / 2, map_y + cell / 2),
              (std::array<int, 3>{160, 160, 160}));
    // The corner is white background.
    EXPECT_EQ(pixel(0, static_cast<int>(png.height) - 1), (std::array<int, 3>{255, 255, 255}));
    EXPECT_TRUE(temp_files_in(dir()).empty());
}

TEST_F(IoTest, PngMapOfUniformFieldDoesNotDivideByZero) {
    ehm::io::GridImage grid;
    grid.nx = 3;
    grid.ny = 2;
    grid.values.assign(6, 5.0);
    grid.title = "uniform";
    ehm::io::write_png_map(dir() / "uniform.png", grid);
    EXPECT_TRUE(fs::exists(dir() / "uniform.png"));
}

TEST(DrawText, DrawsDotsForTextAndNoneForSpace) {
    const int w = 100, h = 20;
    auto count_drawn = [&](const std::string &text) {
        std::vector<unsigned char> rgb(3 * w * h, 255);
        ehm::io::draw_text(rgb, w, h, 2, 2, text, 1, 0, 0, 0);
        int drawn = 0;
        for (std::size_t k = 0; k < rgb.size(); k += 3)
            drawn += rgb[k] != 255 ? 1 : 0;
        return drawn;
    };
    EXPECT_GT(count_drawn("1.5e+06"), 20);
    EXPECT_EQ(count_drawn(" "), 0);

    // Text running off every edge is clipped, not written out of bounds.
    std::vector<unsigned char> rgb(3 * w * h, 255);
    ehm::io::draw_text(rgb, w, h, -7, -3, "clipped text that is far too long", 3, 0, 0, 0);
    EXPECT_EQ(rgb.size(), static_cast<std::size_t>(3 * w * h));
}

TEST_F(IoTest, AtomicWriteLeavesNoTempFileAndReplacesContent) {
    const fs::path path = dir() / "out.txt";
    ehm::io::write_file_atomic(path, "first version, longer than the second");
    ehm::io::write_file_atomic(path, std::string("second\0binary", 13));
    EXPECT_EQ(read_all(path), std::string("second\0binary", 13));
    EXPECT_TRUE(temp_files_in(dir()).empty());
}

TEST_F(IoTest, AtomicWriteIntoMissingFolderThrowsRunErrorNamingPath) {
    const fs::path path = dir() / "no_such_folder" / "out.txt";
    try {
        ehm::io::write_file_atomic(path, "x");
        FAIL() << "expected RunError";
    } catch (const ehm::RunError &e) {
        EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find(std::strerror(ENOENT)), std::string::npos) << e.what();
    }
    EXPECT_TRUE(temp_files_in(dir()).empty());
}

#include "ehm/io/curve_plot.hpp"

TEST(CurvePlot, WritesAPngOfTheRequestedSizeWithTheCurveDrawn) {
    const auto dir = std::filesystem::temp_directory_path() / "ehm-curve-test";
    std::filesystem::create_directories(dir);
    ehm::io::CurvePlot plot;
    plot.title = "t";
    plot.curves.push_back({{0.0, 1.0, 2.0}, {0.0, 1.0, 4.0}});
    ehm::io::write_curve_png(dir / "c.png", plot, 400, 300);
    png_image image{};
    image.version = PNG_IMAGE_VERSION;
    ASSERT_TRUE(png_image_begin_read_from_file(&image, (dir / "c.png").c_str()));
    EXPECT_EQ(image.width, 400u);
    EXPECT_EQ(image.height, 300u);
    image.format = PNG_FORMAT_RGB;
    std::vector<unsigned char> rgb(PNG_IMAGE_SIZE(image));
    ASSERT_TRUE(png_image_finish_read(&image, nullptr, rgb.data(), 0, nullptr));
    int blue = 0; // the curve's colour
    for (std::size_t k = 0; k + 2 < rgb.size(); k += 3)
        blue += rgb[k] == 30 && rgb[k + 1] == 80 && rgb[k + 2] == 200;
    EXPECT_GT(blue, 200);
    std::filesystem::remove_all(dir);
}

// The checkpoint container: values and texts come back exactly; a damaged, truncated or
// foreign file is refused with a message naming it.

TEST(Checkpoint, RoundTripsValuesAndDetectsDamage) {
    const auto path = std::filesystem::temp_directory_path() / "ehm-test-checkpoint.ckpt";
    ehm::io::CheckpointWriter w;
    const std::vector<double> a{1.0, -2.5, 1e-300, std::nan("")};
    const std::vector<std::uint16_t> b{1, 65535};
    std::vector<Eigen::Vector2d> v{{1, 2}, {3, 4}};
    w.add<double>("a", a);
    w.add<std::uint16_t>("b", b);
    w.add_value<long>("step", 42);
    w.add_vectors<2>("v", std::span<const Eigen::Vector2d>(v));
    w.add_text("t", std::string("x,y\n1,2\n\0z", 10));
    w.write(path);
    ehm::io::CheckpointReader r(path);
    const auto a2 = r.get<double>("a");
    ASSERT_EQ(a2.size(), 4u);
    EXPECT_EQ(std::memcmp(a2.data(), a.data(), 4 * sizeof(double)), 0); // NaN bits too
    EXPECT_EQ(r.get<std::uint16_t>("b"), b);
    EXPECT_EQ(r.value<long>("step"), 42);
    std::vector<Eigen::Vector2d> v2(2);
    r.fill_vectors<2>("v", std::span<Eigen::Vector2d>(v2));
    EXPECT_EQ(v2[1], v[1]);
    EXPECT_EQ(r.text("t"), std::string("x,y\n1,2\n\0z", 10));
    EXPECT_THROW((void)r.get<double>("missing"), ehm::RunError);
    EXPECT_THROW((void)r.get<double>("b"), ehm::RunError); // wrong element size
    std::vector<double> wrong(3);
    EXPECT_THROW(r.fill<double>("a", std::span<double>(wrong)), ehm::RunError);

    std::string bytes;
    {
        std::ifstream in(path, std::ios::binary);
        bytes.assign(std::istreambuf_iterator<char>(in), {});
    }
    auto write_bytes = [&](const std::string &s) {
        std::ofstream out(path, std::ios::binary | std::ios::trunc);
        out << s;
    };
    auto message = [&] {
        try {
            ehm::io::CheckpointReader bad(path);
        } catch (const ehm::RunError &e) {
            return std::string(e.what());
        }
        return std::string();
    };
    std::string flipped = bytes;
    flipped[40] ^= 1;
    write_bytes(flipped);
    EXPECT_NE(message().find("checksum"), std::string::npos);
    write_bytes(bytes.substr(0, bytes.size() - 5));
    EXPECT_NE(message().find("checksum"), std::string::npos);
    write_bytes("not a checkpoint at all");
    EXPECT_NE(message().find("not an ehmsph checkpoint"), std::string::npos);
    std::string version = bytes;
    version[8] = 9;
    write_bytes(version);
    EXPECT_NE(message().find("format version 9"), std::string::npos);
    std::filesystem::remove(path);
}

// A distributed run's checkpoint: each rank's piece holds its particles' entries (rows of
// per-particle arrays, links of per-link arrays, matrices' doubles, its items of an array
// of items such as contact slots), rank 0's also the ghosts' tail; the manifest the rest. Read back
// through the manifest, the pieces of three ranks with interleaved parts give the arrays whole (an
// empty one too), as one rank's file does; a missing piece, a piece of another checkpoint and
// pieces that overlap or leave a gap are refused.
TEST(Checkpoint, PiecesOfThreeRanksGiveTheWholeStateBack) {
    const auto dir = std::filesystem::temp_directory_path() / "ehm-test-pieces";
    std::filesystem::remove_all(dir);
    const auto manifest = dir / "step_000000000010.ckpt";
    std::filesystem::create_directories(ehm::io::pieces_folder(manifest));
    constexpr ehm::Index n = 7;                                        // owned particles
    const std::vector<std::int64_t> offsets{0, 2, 2, 5, 6, 9, 10, 13}; // links per particle
    const std::vector<std::vector<ehm::Index>> parts{{0, 3, 6}, {1, 4}, {2, 5}};
    std::vector<double> head{1, 2, 3, 4, 5, 6, 7, -8, -9}; // two ghosts after the owned
    std::vector<std::uint8_t> factor(13);
    for (std::size_t k = 0; k < factor.size(); ++k)
        factor[k] = static_cast<std::uint8_t>(100 + k);
    std::vector<Eigen::Matrix2d> stress(n);
    for (ehm::Index i = 0; i < n; ++i)
        stress[i] << i, 10 * i, 100 * i, 1000 * i;
    long step = 10;
    std::vector<double> unused;
    std::vector<std::int32_t> slots{50, 51, 52, 53, 54}; // items: slot q is rank q % 3's
    const auto original_slots = slots;
    const auto original_head = head;
    const auto original_factor = factor;
    const auto original_stress = stress;

    auto register_all = [&](ehm::FieldStore &store, const std::vector<ehm::Index> *mine,
                            int rank = -1) {
        ehm::io::KeptRows rows, link_rows, slot_rows;
        if (mine) {
            rows = {*mine, n, {}, {}};
            link_rows = {*mine, n, offsets, {}};
            slot_rows.items = [rank, &slots] {
                std::vector<ehm::Index> own;
                for (std::size_t q = 0; q < slots.size(); ++q)
                    if (int(q % 3) == rank)
                        own.push_back(ehm::Index(q));
                return own;
            };
        }
        store.keep_growing("slots", slots, slot_rows);
        store.keep("head", head, rows);
        store.keep("link_factor", factor, link_rows);
        store.keep<2, 2>("stress", stress, rows);
        store.keep("unused", unused, rows); // an array the run does not use: empty
        store.keep_value("step", step);
    };
    auto write_pieces = [&](const std::vector<std::vector<ehm::Index>> &owners) {
        std::vector<std::uint32_t> crcs;
        for (int r = 0; r < int(owners.size()); ++r) {
            ehm::FieldStore store;
            register_all(store, &owners[r], r);
            ehm::io::CheckpointWriter whole;
            store.save(whole);
            crcs.push_back(ehm::io::checkpoint_piece(whole, store.distributed(), r)
                               .write(ehm::io::piece_path(manifest, r), true));
        }
        ehm::FieldStore store0;
        register_all(store0, &owners[0], 0);
        ehm::io::CheckpointWriter whole;
        store0.save(whole);
        ehm::io::checkpoint_manifest(whole, store0.distributed(), crcs).write(manifest);
    };
    auto restore = [&] {
        std::fill(head.begin(), head.end(), 0.0);
        std::fill(factor.begin(), factor.end(), 0);
        std::fill(stress.begin(), stress.end(), Eigen::Matrix2d::Zero());
        slots.clear();
        step = 0;
        ehm::FieldStore store;
        register_all(store, nullptr);
        const ehm::io::CheckpointReader reader(manifest);
        store.restore(reader);
        return reader.pieces();
    };
    auto refusal = [&] {
        try {
            restore();
        } catch (const ehm::RunError &e) {
            return std::string(e.what());
        }
        return std::string();
    };

    write_pieces(parts);
    EXPECT_TRUE(std::filesystem::exists(dir / "step_000000000010.pieces" / "rank_0002.ckpt"));
    {
        const ehm::io::CheckpointReader m(dir / "step_000000000010.pieces" / "rank_0001.ckpt");
        EXPECT_EQ(m.get<double>("head"), (std::vector<double>{2, 5})); // rank 1's rows only
        EXPECT_EQ(m.get<std::int32_t>("slots"), (std::vector<std::int32_t>{51, 54}));
        EXPECT_EQ(m.get<std::uint8_t>("link_factor"),
                  (std::vector<std::uint8_t>{106, 107, 108})); // particle 1 has none
    }
    EXPECT_EQ(restore(), 3);
    EXPECT_EQ(head, original_head); // the ghosts' tail from rank 0's piece
    EXPECT_EQ(factor, original_factor);
    EXPECT_EQ(stress, original_stress);
    EXPECT_EQ(slots, original_slots); // items that come and go, read back whole
    EXPECT_EQ(step, 10);

    // A piece of another checkpoint (rank 1's with other values) is not this manifest's.
    const auto rank1 = ehm::io::piece_path(manifest, 1);
    std::filesystem::copy_file(rank1, dir / "keep.ckpt");
    head[1] = 42.0;
    {
        ehm::FieldStore store;
        register_all(store, &parts[1], 1);
        ehm::io::CheckpointWriter whole;
        store.save(whole);
        (void)ehm::io::checkpoint_piece(whole, store.distributed(), 1).write(rank1, true);
    }
    EXPECT_NE(refusal().find("belongs to another checkpoint"), std::string::npos) << refusal();
    std::filesystem::remove(rank1);
    EXPECT_NE(refusal().find("rank_0001.ckpt"), std::string::npos) << refusal();
    std::filesystem::copy_file(dir / "keep.ckpt", rank1);
    EXPECT_EQ(restore(), 3);

    // Parts that overlap, and parts that leave particle 6 out.
    write_pieces({{0, 3, 6}, {1, 4, 6}, {2, 5}});
    EXPECT_NE(refusal().find("repeats entry"), std::string::npos) << refusal();
    write_pieces({{0, 3}, {1, 4}, {2, 5}});
    EXPECT_NE(refusal().find("is not covered"), std::string::npos) << refusal();
    std::filesystem::remove_all(dir);
}

// A frame field that fills fewer values than particles x components is a stage's bug: the
// frame refuses it by name instead of reading past the field's end, and writes no file.
TEST(Frames, AFieldShorterThanItsParticlesIsRefusedByName) {
    using namespace ehm;
    Box<2> box;
    box.hi = Vec<2>(4.0, 3.0);
    const auto lattice = make_lattice(box, 1.0);
    const auto particles = fill_lattice(lattice, {});
    const auto dir =
        std::filesystem::temp_directory_path() / ("ehm-frames-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir / "fields");
    FieldStore store;
    store.add_frame_field("", "short_field", 2, [&](std::vector<double> &v) {
        v.assign(static_cast<std::size_t>(particles.owned), 1.0); // one component, not two
    });
    FrameWriterOptions options;
    options.out = dir;
    FrameWriter<2> writer(options, store, lattice, particles, [&] {
        return std::span<const Vec<2>>(particles.position).first(particles.owned);
    });
    store.next_frame();
    try {
        writer.frame(0, 0.0);
        ADD_FAILURE() << "the short field was written";
    } catch (const std::logic_error &e) {
        EXPECT_NE(std::string(e.what()).find("'short_field'"), std::string::npos) << e.what();
    }
    EXPECT_TRUE(std::filesystem::is_empty(dir / "fields"));
    std::filesystem::remove_all(dir);
}
