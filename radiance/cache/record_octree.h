// An octree over spherical record extents (centre, reach), as in Mitsuba's
// irradiance cache: each record is stored in every node, at the depth whose
// cell size is at least twice its reach, that its extent overlaps; a lookup
// walks the single root-to-leaf path of the query point and calls back for
// the records whose extent contains the point, each once (a node keeps each
// record's centre and reach beside its id, so the test reads no record).
#pragma once

#include "core/util/math.h"

#include <array>
#include <memory>
#include <vector>

namespace trc {

class RecordOctree {
public:
    /// The root cell: a cube containing `bounds` (enlarged by 1%); records
    /// outside it are kept in the root.
    explicit RecordOctree(const Eigen::AlignedBox3f &bounds, int maxDepth = 16);

    void insert(uint32_t id, const Point3f &centre, float reach);
    /// Calls visit(id) for every record whose extent (its ball, widened by a relative 1e-5 against rounding)
    /// contains p, in insertion order per node from the root down.
    template <class F> void lookup(const Point3f &p, F &&visit) const {
        const Node *node = root_.get();
        Point3f lo = origin_;
        float size = size_;
        while (node) {
            for (const Entry &e : node->entries)
                if ((p - e.centre).squaredNorm() <= e.reach2) visit(e.id);
            size *= 0.5f;
            int child = 0;
            for (int a = 0; a < 3; ++a)
                if (p[a] >= lo[a] + size) {
                    child |= 1 << a;
                    lo[a] += size;
                }
            node = node->children[size_t(child)].get();
        }
    }
    /// Every record stored in a cell that overlaps the ball (c, radius), sorted
    /// and without repeats: a superset of the records whose centre is in the ball.
    std::vector<uint32_t> queryBall(const Point3f &c, float radius) const;
    size_t nodeCount() const { return nodes_; }

private:
    struct Entry {
        Point3f centre;
        float reach2; ///< (reach (1 + 1e-5))^2; NaN for a NaN reach, which no lookup then sees
        uint32_t id;
    };
    struct Node {
        std::vector<Entry> entries;
        std::array<std::unique_ptr<Node>, 8> children;
    };
    static Entry entry(uint32_t id, const Point3f &centre, float reach);
    void collect(const Node &node, const Point3f &lo, float size, const Point3f &c, float radius, std::vector<uint32_t> &out) const;
    void insertAt(Node &node, const Point3f &lo, float size, int depth, int targetDepth, uint32_t id, const Point3f &c, float reach);

    std::unique_ptr<Node> root_;
    Point3f origin_;
    float size_;
    int maxDepth_;
    size_t nodes_ = 1;
};

} // namespace trc
