// The partition stage: pieces cover every face once and are disks; a cut follows a ridge
// of curvature laid on a known sheet; manual targets replace the automatic choice.
#include <gtest/gtest.h>

#include <cmath>

#include "partition/partition.hpp"
#include "partition/search.hpp"
#include "phantom/phantom.hpp"
#include "support/pipeline.hpp"

namespace rvmedial {
namespace {

using testing::StageRun;

StageRun run(const PhantomParams& p) {
  return testing::run_stages(make_phantom(p));
}

void expect_pieces_cover(const Scaffold& s, const Partition& p) {
  ASSERT_EQ(p.face_piece.size(), static_cast<std::size_t>(s.complex.face_count()));
  std::vector<int> faces(p.pieces.size(), 0);
  for (std::size_t f = 0; f < p.face_piece.size(); ++f) {
    const int piece = p.face_piece[f];
    ASSERT_GE(piece, 0);
    ASSERT_LT(piece, static_cast<int>(p.pieces.size()));
    EXPECT_EQ(p.pieces[static_cast<std::size_t>(piece)].sheet,
              s.face_sheet[f]);  // inside its sheet
    ++faces[static_cast<std::size_t>(piece)];
  }
  for (std::size_t k = 0; k < p.pieces.size(); ++k) {
    EXPECT_EQ(faces[k], p.pieces[k].faces);
    EXPECT_TRUE(p.pieces[k].disk())
        << "piece " << k << ": Euler " << p.pieces[k].euler_characteristic << ", "
        << p.pieces[k].boundary_loops << " boundary loops";
  }
}

// An ellipsoid's sheet has no A1A3 point to cut from: one piece, a disk.
TEST(Partition, EllipsoidIsOnePiece) {
  PhantomParams p;
  p.semi_axes = {40, 25, 15};
  const StageRun r = run(p);
  const Partition part = partition(r.scaffold, r.curvature);
  EXPECT_TRUE(part.cuts.empty());
  ASSERT_EQ(part.pieces.size(), 1u);
  expect_pieces_cover(r.scaffold, part);
}

double distance_to_segment(const Eigen::Vector3d& x, const Eigen::Vector3d& a,
                           const Eigen::Vector3d& b) {
  const double t = std::clamp((x - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
  return (x - (a + t * (b - a))).norm();
}

// The sheet of the interior medial vertex nearest (-25, -15, 0): the rounded box's edge sheet
// at its vertical edge x = -30, y = -20.
int edge_sheet(const Scaffold& s) {
  int sheet = -1;
  double best = 1e300;
  for (int v = 0; v < s.complex.vertex_count(); ++v) {
    const double d = (s.complex.vertices.row(v).transpose() - Eigen::Vector3d(-25, -15, 0)).norm();
    if (s.vertex_kind[static_cast<std::size_t>(v)] == PointKind::Interior && d < best) {
      best = d;
      sheet = s.vertex_sheet(v);
    }
  }
  return sheet;
}

// The box's edge sheet at the vertical edge x = -30, y = -20 is the triangle (-30,-20,-12),
// (-30,-20,12), (-18,-8,0), with A1A3 points at its rim's ends. Lay a ridge of curvature
// (|K| = 0.5 /mm^2 within 0.8 mm, 0.001 elsewhere) along the polyline from the top corner to
// (-22,-12,0), inside the triangle, and on to the bottom corner: the cut must run along it
// (every vertex inside the sheet within 1.5 mm), leaving pieces of about 2/3 and 1/3.
TEST(Partition, CutFollowsARidge) {
  PhantomParams p;
  p.shape = PhantomShape::RoundedBox;
  StageRun r = run(p);
  const Eigen::Vector3d top(-30, -20, 12), mid(-22, -12, 0), bottom(-30, -20, -12);
  const int sheet = edge_sheet(r.scaffold);
  ASSERT_GE(sheet, 0);
  auto ridge = [&](const Eigen::Vector3d& x) {
    return std::min(distance_to_segment(x, top, mid), distance_to_segment(x, mid, bottom));
  };
  for (int v = 0; v < r.scaffold.complex.vertex_count(); ++v)
    r.curvature.gaussian[static_cast<std::size_t>(v)] =
        ridge(r.scaffold.complex.vertices.row(v).transpose()) < 0.8 ? 0.5 : 0.001;
  r.curvature.sheet_mean_abs[static_cast<std::size_t>(sheet)] = 0.01;
  // The 1/3 side is about 1 % of the box's whole medial axis (the edge sheet is a triangle of
  // about 200 mm^2 on an axis of about 6,500): half the usual floor lets the test be about
  // the ridge, not the floor.
  PartitionParams params;
  params.min_part_share = 0.005;
  const Partition part = partition(r.scaffold, r.curvature, params);
  int on_sheet = 0;
  for (const Cut& c : part.cuts) {
    if (c.sheet != sheet) continue;
    ++on_sheet;
    double worst = 0;
    for (int v : c.vertices)
      if (r.curvature.fixed[static_cast<std::size_t>(v)] == 0)
        worst = std::max(worst, ridge(r.scaffold.complex.vertices.row(v).transpose()));
    EXPECT_LT(worst, 1.5);
    std::printf("ridge cut: %zu vertices, %.1f mm, farthest inner vertex %.2f mm from the ridge\n",
                c.vertices.size(), c.length_mm, worst);
  }
  EXPECT_EQ(on_sheet, 1);
  std::vector<double> areas;
  for (const Piece& piece : part.pieces)
    if (piece.sheet == sheet) areas.push_back(piece.area_mm2);
  ASSERT_EQ(areas.size(), 2u);
  const double small = std::min(areas[0], areas[1]) / (areas[0] + areas[1]);
  EXPECT_NEAR(small, 1.0 / 3.0, 0.08);
  expect_pieces_cover(r.scaffold, part);
}

// The scaffold carries its face edges and areas for the partition, the surface map and the
// topology report; a scaffold without them (built by hand, or emptied) must give the same
// results from edges and areas rebuilt.
TEST(Partition, ScaffoldWithoutItsEdgesGivesTheSameResults) {
  PhantomParams p;
  p.shape = PhantomShape::RoundedBox;
  const StageRun r = run(p);
  ASSERT_TRUE(detail::fits(r.scaffold.face_edges, r.scaffold.complex.face_vertices));
  EXPECT_EQ(r.scaffold.face_area, face_areas(r.scaffold.complex));
  Scaffold bare = r.scaffold;
  bare.face_edges = {};
  bare.face_area = {};
  const Partition a = partition(r.scaffold, r.curvature), b = partition(bare, r.curvature);
  EXPECT_EQ(a.face_piece, b.face_piece);
  for (std::size_t k = 0; k < std::min(a.pieces.size(), b.pieces.size()); ++k)
    EXPECT_EQ(a.pieces[k].area_mm2, b.pieces[k].area_mm2);
  ASSERT_EQ(a.cuts.size(), b.cuts.size());
  for (std::size_t k = 0; k < a.cuts.size(); ++k) EXPECT_EQ(a.cuts[k].vertices, b.cuts[k].vertices);
  ASSERT_EQ(a.pieces.size(), b.pieces.size());
  for (std::size_t k = 0; k < a.pieces.size(); ++k)
    EXPECT_EQ(a.pieces[k].euler_characteristic, b.pieces[k].euler_characteristic);
  const ComplexTopology t = topology(r.scaffold.complex, &r.scaffold.face_edges),
                        u = topology(r.scaffold.complex);
  EXPECT_EQ(t.edges, u.edges);
  EXPECT_EQ(t.euler_characteristic, u.euler_characteristic);
  for (int n = 0; n < 4; ++n) EXPECT_EQ(t.edges_by_face_count[n], u.edges_by_face_count[n]);
  EXPECT_GT(t.edges_by_face_count[2], 0);  // seams: the box's edge sheets meet the centre
}

// Recursive subdivision. On the same edge sheet, a first cut along the ridge top - mid -
// bottom (given as a manual target, so that nothing else competes), and a second ridge from
// mid to the sheet's corner A = (-18, -8, 0), an A1^4 point where it meets the central sheet.
// The second ridge starts on the first cut, so only recursion can find it: off (the default),
// two pieces; one round, three, the new cut along the second ridge (within 1.5 mm), starting
// on the first cut and ending at A; the thin piece on the other side of the first cut holds
// only the first ridge's curvature, which a recursive cut may not use, so it stays whole.
TEST(Partition, RecursiveSubdivisionFindsARidgeThatStartsOnACut) {
  PhantomParams p;
  p.shape = PhantomShape::RoundedBox;
  StageRun r = run(p);
  const Eigen::Vector3d top(-30, -20, 12), mid(-22, -12, 0), bottom(-30, -20, -12),
      corner(-18, -8, 0);
  const int sheet = edge_sheet(r.scaffold);
  ASSERT_GE(sheet, 0);
  auto first = [&](const Eigen::Vector3d& x) {
    return std::min(distance_to_segment(x, top, mid), distance_to_segment(x, mid, bottom));
  };
  auto second = [&](const Eigen::Vector3d& x) { return distance_to_segment(x, mid, corner); };
  for (int v = 0; v < r.scaffold.complex.vertex_count(); ++v) {
    const Eigen::Vector3d x = r.scaffold.complex.vertices.row(v).transpose();
    r.curvature.gaussian[static_cast<std::size_t>(v)] =
        first(x) < 0.8 || second(x) < 0.8 ? 0.5 : 0.001;
  }
  r.curvature.sheet_mean_abs[static_cast<std::size_t>(sheet)] = 0.01;
  ManualTarget m;
  m.source = top;
  m.target = bottom;
  auto pieces_on_sheet = [&](const Partition& part) {
    int n = 0;
    for (const Piece& piece : part.pieces) n += piece.sheet == sheet;
    return n;
  };
  PartitionParams fp;
  fp.min_part_share = 0.002;  // the pieces are 0.3-1 % of the axis (CutFollowsARidge)
  const Partition flat = partition(r.scaffold, r.curvature, fp, {m});
  EXPECT_EQ(pieces_on_sheet(flat), 2);
  PartitionParams rp = fp;
  rp.recursive_levels = 3;
  const Partition deep = partition(r.scaffold, r.curvature, rp, {m});
  EXPECT_EQ(pieces_on_sheet(deep), 3);
  int recursive = 0;
  for (const Cut& c : deep.cuts) {
    // (The curvature laid on every vertex makes ridges on the neighbouring sheets too, near
    // the box's corners; only this sheet's story is known.)
    if (c.level == 0 || c.sheet != sheet) continue;
    ++recursive;
    EXPECT_EQ(c.level, 1);
    double worst = 0;
    for (int v : c.vertices)
      if (r.curvature.fixed[static_cast<std::size_t>(v)] == 0)
        worst = std::max(worst, second(r.scaffold.complex.vertices.row(v).transpose()));
    EXPECT_LT(worst, 1.5);
    EXPECT_LT(first(r.scaffold.complex.vertices.row(c.vertices.front()).transpose()), 1.0);
    EXPECT_LT((r.scaffold.complex.vertices.row(c.vertices.back()).transpose() - corner).norm(),
              2.5);
    std::printf(
        "recursive cut: %zu vertices, %.1f mm, farthest inner vertex %.2f mm from the "
        "second ridge\n",
        c.vertices.size(), c.length_mm, worst);
  }
  EXPECT_EQ(recursive, 1);
  expect_pieces_cover(r.scaffold, deep);
}

// The twisted slab (phantom/twisted_slab.hpp, alpha 0.3, w 6 mm, 50 x 24 mm with a hole of
// 5 mm): its medial axis is the twisted annulus S, whose Gaussian curvature
// -(alpha/w)^2 sech^4(u/w) / (1 + |grad f|^2)^2 makes a ridge along u = 0 from the hole to the
// outer rim (0.0025 /mm^2 at its centre, 25 times less beyond |u| = 2w). The sheet is an
// annulus, so the partition's disk-making cut joins its two rims, and the cheapest path between
// them is the ridge: every inner vertex of the cut within w / 2 = 3 mm of u = 0 (the band's
// central half), 1.5 mm on average. (The smoothed Voronoi axis measures |K| a few times above
// the exact value, sampling noise, so the cut wanders about the ridge: over target edges of
// 0.8-1.1 mm its farthest inner vertex measured 1.2-2.9 mm from u = 0, 0.5-1.8 mm on
// average; with CGAL remeshing instead of the relaxation 0.8-4.1 mm.)
TEST(Partition, DiskCutFollowsTheTwistedSlabsRidge) {
  PhantomParams p;
  p.shape = PhantomShape::TwistedSlab;
  const StageRun r = run(p);
  const ComplexTopology t = topology(r.scaffold.complex);
  EXPECT_EQ(t.euler_characteristic, 0);
  EXPECT_EQ(t.components, 1);
  const ScaffoldCounts n = r.scaffold.counts();
  EXPECT_EQ(n.sheets, 1);  // (its rims carry a few A1A3 points of sampling noise, whose
                           // automatic cuts the rules reject)
  const Partition part = partition(r.scaffold, r.curvature);
  ASSERT_EQ(part.cuts.size(), 1u);
  ASSERT_EQ(part.pieces.size(), 1u);
  EXPECT_TRUE(part.pieces[0].disk());
  const Cut& c = part.cuts[0];
  double worst = 0, sum = 0;
  int inner = 0;
  for (int v : c.vertices)
    if (!r.curvature.fixed[static_cast<std::size_t>(v)]) {
      const double u = std::abs(r.scaffold.complex.vertices(v, 0));
      worst = std::max(worst, u);
      sum += u;
      ++inner;
    }
  ASSERT_GT(inner, 0);
  std::printf(
      "twisted slab: cut of %zu vertices, %.1f mm, inner vertices %.2f mm from the ridge u = 0 "
      "on average, %.2f mm at most; sheet mean |K| %.5f, cut %.5f /mm^2\n",
      c.vertices.size(), c.length_mm, sum / inner, worst, r.curvature.sheet_mean_abs[0],
      c.mean_abs_curvature);
  EXPECT_LT(worst, 3.0);
  EXPECT_LT(sum / inner, 1.5);
  EXPECT_GT(c.mean_abs_curvature, 2 * r.curvature.sheet_mean_abs[0]);
  // It joins the hole's rim (radius 5) to the outer rim (|v| = 12).
  const Eigen::Vector3d a = r.scaffold.complex.vertices.row(c.vertices.front()).transpose(),
                        b = r.scaffold.complex.vertices.row(c.vertices.back()).transpose();
  EXPECT_NEAR(std::min(a.head<2>().norm(), b.head<2>().norm()), 5, 1.0);
  EXPECT_NEAR(std::max(std::abs(a.y()), std::abs(b.y())), 12, 1.0);
}

// A manual target: the cut goes from the A1A3 point nearest the source to the rim vertex
// nearest the target, and splits that sheet in two.
TEST(Partition, ManualTargetReplacesTheChoice) {
  PhantomParams p;
  p.shape = PhantomShape::RoundedBox;
  const StageRun r = run(p);
  const Partition automatic = partition(r.scaffold, r.curvature);
  ManualTarget m;
  m.source = {-30, -20, 12};
  m.target = {-30, 5, 12};  // on the box edge x = -30, z = 12: a rim
  const Partition manual = partition(r.scaffold, r.curvature, {}, {m});
  ASSERT_EQ(manual.cuts.size(), 1u);
  const Cut& c = manual.cuts[0];
  EXPECT_TRUE(c.manual);
  EXPECT_LT((r.scaffold.complex.vertices.row(c.vertices.back()).transpose() - m.target).norm(),
            1.5);
  EXPECT_LT((r.scaffold.complex.vertices.row(c.vertices.front()).transpose() - m.source).norm(),
            2.0);
  EXPECT_EQ(manual.pieces.size(), automatic.pieces.size() + 1);
  expect_pieces_cover(r.scaffold, manual);
}

// A search set-up on the rounded box: the sheet with the most rim vertices, its rim as the
// targets, and one interior vertex of it as the source.
struct RimSearch {
  int sheet = 0;
  int source = -1;
  std::vector<char> is_target;
};

RimSearch rim_search(const partition_detail::Context& x) {
  RimSearch out;
  for (std::size_t k = 0; k < x.rim.size(); ++k)
    if (x.rim[k].size() > x.rim[static_cast<std::size_t>(out.sheet)].size())
      out.sheet = static_cast<int>(k);
  out.is_target.assign(static_cast<std::size_t>(x.s.complex.vertex_count()), 0);
  for (int v : x.rim[static_cast<std::size_t>(out.sheet)])
    out.is_target[static_cast<std::size_t>(v)] = 1;
  for (const auto& [i, a, b] : x.sheet_edges[static_cast<std::size_t>(out.sheet)]) {
    const int v = x.e.ends[static_cast<std::size_t>(i)][0];
    if (partition_detail::passable(x, v)) {
      out.source = v;
      break;
    }
  }
  return out;
}

// Trial cuts from one pool: the parts TrialParts finds for a trial are those of a full
// union-find of the sheet (part_areas). Trials: paths from one interior vertex to rim
// vertices, alone (no split) and in pairs (two paths to the rim divide the sheet).
TEST(Partition, TrialPartsAgreeWithAFullCount) {
  PhantomParams p;
  p.shape = PhantomShape::RoundedBox;
  const StageRun r = run(p);
  const PartitionParams params;
  partition_detail::Context x = partition_detail::make_context(r.scaffold, r.curvature, params);
  const RimSearch rs = rim_search(x);
  const int sheet = rs.sheet, source = rs.source;
  const std::vector<char>& is_target = rs.is_target;
  ASSERT_GE(source, 0);
  const partition_detail::Search search = partition_detail::dijkstra(x, sheet, {source}, is_target);
  std::vector<std::vector<int>> paths;
  std::vector<int> pool, path;
  for (int v : x.rim[static_cast<std::size_t>(sheet)]) {
    if (search.cost[static_cast<std::size_t>(v)] >= 1e300 || paths.size() == 12) continue;
    partition_detail::trace(x, search, v, sheet, 0, path);
    paths.push_back(path);
    pool.insert(pool.end(), path.begin(), path.end());
  }
  ASSERT_GE(paths.size(), 4u);
  const partition_detail::TrialParts trial(x, sheet, pool);
  auto sorted = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v;
  };
  auto expect_same = [&](const std::vector<int>& cut) {
    const std::vector<double> fast = sorted(trial(cut)), full = sorted(part_areas(x, sheet, cut));
    EXPECT_EQ(fast.size(), full.size());
    for (std::size_t k = 0; k < std::min(fast.size(), full.size()); ++k)
      EXPECT_NEAR(fast[k], full[k], 1e-9 * full[k]);
    return full.size();
  };
  const std::size_t whole = expect_same({});
  std::size_t most = whole;
  for (std::size_t a = 0; a < paths.size(); ++a) {
    expect_same(paths[a]);
    for (std::size_t b = a + 1; b < paths.size(); ++b) {
      std::vector<int> both = paths[a];
      both.insert(both.end(), paths[b].begin(), paths[b].end());
      most = std::max(most, expect_same(both));
    }
  }
  EXPECT_GT(most, whole);  // some pair divides the sheet
}

// The search that stops after the cheapest targets finds exactly what the full one finds for
// them: same costs, same paths; every other target it reached keeps a higher cost.
TEST(Partition, SearchStoppedEarlyAgreesOnTheCheapestTargets) {
  PhantomParams p;
  p.shape = PhantomShape::RoundedBox;
  const StageRun r = run(p);
  const PartitionParams params;
  const partition_detail::Context x =
      partition_detail::make_context(r.scaffold, r.curvature, params);
  const RimSearch rs = rim_search(x);
  const int sheet = rs.sheet, source = rs.source;
  const std::vector<char>& is_target = rs.is_target;
  const auto nv = is_target.size();
  ASSERT_GE(source, 0);
  const partition_detail::Search full = partition_detail::dijkstra(x, sheet, {source}, is_target);
  std::vector<std::pair<double, int>> reached;
  for (std::size_t v = 0; v < nv; ++v)
    if (is_target[v] && full.cost[v] < 1e300)
      reached.emplace_back(full.cost[v], static_cast<int>(v));
  std::sort(reached.begin(), reached.end());
  const int k = 7;
  ASSERT_GT(reached.size(), static_cast<std::size_t>(2 * k));
  const partition_detail::Search early =
      partition_detail::dijkstra(x, sheet, {source}, is_target, {}, {}, k);
  const double kth = reached[static_cast<std::size_t>(k - 1)].first;
  int settled = 0;
  for (const auto& [cost, v] : reached) {
    if (cost <= kth) {
      ++settled;
      EXPECT_EQ(early.cost[static_cast<std::size_t>(v)], cost);
      for (int w = v; w >= 0; w = full.previous[static_cast<std::size_t>(w)])
        ASSERT_EQ(early.previous[static_cast<std::size_t>(w)],
                  full.previous[static_cast<std::size_t>(w)]);
    } else {
      EXPECT_GT(early.cost[static_cast<std::size_t>(v)], kth);
    }
  }
  EXPECT_GE(settled, k);
  // It did stop early: some target the full search reached, it did not.
  int unreached = 0;
  for (const auto& [cost, v] : reached)
    unreached += early.cost[static_cast<std::size_t>(v)] >= 1e300;
  EXPECT_GT(unreached, 0);
}

// A sheet with a hole that no ridge cut reaches: the twisted slab with its curvature made flat
// (the same |K| everywhere, so no path follows a ridge and no automatic cut passes the ridge
// rule). The disk-making cut must still join the hole to the outer rim: one piece, a disk.
TEST(Partition, HoleWithNoRidgeIsStillCutToADisk) {
  PhantomParams p;
  p.shape = PhantomShape::TwistedSlab;
  StageRun r = run(p);
  for (double& k : r.curvature.gaussian) k = 0.001;
  for (double& k : r.curvature.sheet_mean_abs) k = 0.001;
  const Partition part = partition(r.scaffold, r.curvature);
  EXPECT_EQ(part.pieces.size(), 1u);
  EXPECT_GE(part.cuts.size(), 1u);
  expect_pieces_cover(r.scaffold, part);
}

// A solid Moebius band: the torus (major radius 24 mm) whose elliptic cross-section (semi-axes
// 7 and 2.5 mm) turns by half a turn around the loop. The medial axis of each cross-section is
// its major axis (from -(a - b^2/a) to a - b^2/a), so the solid's is a Moebius band: Euler
// characteristic 0 with one boundary loop, which no path between two loops can open. The cut
// graph of a spanning tree must: every piece a disk.
LabelImage moebius_solid() {
  const double R = 24, a = 7, b = 2.5, h = 0.5, half = R + a + 4;
  LabelImage img;
  const int n = static_cast<int>(std::ceil(2 * half / h)) + 1,
            nz = static_cast<int>(std::ceil(2 * (a + 4) / h)) + 1;
  img.size = {n, n, nz};
  img.spacing = {h, h, h};
  img.origin = {-half, -half, -(a + 4)};
  img.voxels.assign(img.voxel_count(), 0);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const double x = img.origin[0] + i * h, y = img.origin[1] + j * h,
                     z = img.origin[2] + k * h;
        const double theta = std::atan2(y, x), rho = std::hypot(x, y) - R;
        const double c = std::cos(theta / 2), s = std::sin(theta / 2);
        const double u = c * rho + s * z, w = -s * rho + c * z;
        if ((u / a) * (u / a) + (w / b) * (w / b) <= 1) img.voxels[img.index(i, j, k)] = 1;
      }
  return img;
}

TEST(Partition, MoebiusBandIsCutToDisks) {
  const StageRun r = testing::run_stages(moebius_solid());
  const ComplexTopology t = topology(r.scaffold.complex);
  EXPECT_EQ(t.euler_characteristic, 0);
  EXPECT_EQ(t.components, 1);
  Partition whole;  // the sheets uncut
  build_pieces(r.scaffold, whole);
  int moebius = 0;
  for (const Piece& piece : whole.pieces)
    moebius += piece.euler_characteristic == 0 && piece.boundary_loops == 1;
  EXPECT_EQ(moebius, 1) << "the band should be one sheet with one boundary loop";
  const Partition part = partition(r.scaffold, r.curvature);
  expect_pieces_cover(r.scaffold, part);
  std::printf("Moebius band: %zu sheets, %zu pieces, %zu cuts\n", r.scaffold.sheets.size(),
              part.pieces.size(), part.cuts.size());
}

}  // namespace
}  // namespace rvmedial
