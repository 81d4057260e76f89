#include "radiance/cache/record_octree.h"

#include <algorithm>

namespace trc {

RecordOctree::RecordOctree(const Eigen::AlignedBox3f &bounds, int maxDepth) : root_(std::make_unique<Node>()), maxDepth_(maxDepth) {
    const Vector3f ext = bounds.isEmpty() ? Vector3f::Ones() : Vector3f(bounds.sizes());
    size_ = std::max(ext.maxCoeff(), 1e-30f) * 1.01f;
    const Point3f centre = bounds.isEmpty() ? Point3f::Zero() : Point3f(bounds.center());
    origin_ = centre - Vector3f::Constant(0.5f * size_);
}

void RecordOctree::insert(uint32_t id, const Point3f &centre, float reach) {
    // The deepest level whose cells are at least twice the reach: the extent overlaps at most 8 of them.
    int depth = 0;
    float cell = size_;
    while (depth < maxDepth_ && cell * 0.5f >= 2.0f * reach) {
        cell *= 0.5f;
        ++depth;
    }
    const Vector3f lo = centre - origin_ - Vector3f::Constant(reach), hi = centre - origin_ + Vector3f::Constant(reach);
    if ((lo.array() > size_).any() || (hi.array() < 0.0f).any()) {
        root_->entries.push_back(entry(id, centre, reach)); // outside the root cube
        return;
    }
    insertAt(*root_, origin_, size_, 0, depth, id, centre, reach);
}

RecordOctree::Entry RecordOctree::entry(uint32_t id, const Point3f &centre, float reach) {
    const float r = reach * (1.0f + 1e-5f);
    return Entry{centre, r * r, id};
}

/// True when the cube [lo, lo + size]^3 overlaps the axis-aligned box of the ball (c, r).
static bool cubeOverlaps(const Point3f &lo, float size, const Point3f &c, float r) {
    for (int a = 0; a < 3; ++a)
        if (c[a] + r < lo[a] || c[a] - r > lo[a] + size) return false;
    return true;
}

std::vector<uint32_t> RecordOctree::queryBall(const Point3f &c, float radius) const {
    std::vector<uint32_t> out;
    collect(*root_, origin_, size_, c, radius, out);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
}

void RecordOctree::collect(const Node &node, const Point3f &lo, float size, const Point3f &c, float radius, std::vector<uint32_t> &out) const {
    for (const Entry &e : node.entries) out.push_back(e.id);
    const float half = 0.5f * size;
    for (int child = 0; child < 8; ++child) {
        if (!node.children[size_t(child)]) continue;
        Point3f clo = lo;
        for (int a = 0; a < 3; ++a)
            if (child & (1 << a)) clo[a] += half;
        if (cubeOverlaps(clo, half, c, radius)) collect(*node.children[size_t(child)], clo, half, c, radius, out);
    }
}

void RecordOctree::insertAt(Node &node, const Point3f &lo, float size, int depth, int targetDepth, uint32_t id, const Point3f &c, float reach) {
    if (depth == targetDepth) {
        node.entries.push_back(entry(id, c, reach));
        return;
    }
    const float half = 0.5f * size;
    for (int child = 0; child < 8; ++child) {
        Point3f clo = lo;
        for (int a = 0; a < 3; ++a)
            if (child & (1 << a)) clo[a] += half;
        if (!cubeOverlaps(clo, half, c, reach)) continue;
        std::unique_ptr<Node> &next = node.children[size_t(child)];
        if (!next) {
            next = std::make_unique<Node>();
            ++nodes_;
        }
        insertAt(*next, clo, half, depth + 1, targetDepth, id, c, reach);
    }
}

} // namespace trc
