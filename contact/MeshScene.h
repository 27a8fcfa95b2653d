// An Embree scene of one triangle mesh (metres, mesh frame M) with its topology and per-vertex curvature; built
// once, then shared read-only across threads as std::shared_ptr<const MeshScene>. Curvatures in 1/m, + convex.
#pragma once

#include "bodies/TriangleMesh.h"

#include <SimTKcommon.h>
#include <embree3/rtcore.h>

#include <array>
#include <vector>

namespace trochlea {

struct MeshSceneOptions {
    // Curvature fit neighbourhood: the vertices within this many edge rings of a vertex, grown (up to 4 rings)
    // until at least min_fit_vertices neighbours take part.
    int curvature_rings = 2;
    int min_fit_vertices = 12;
    // Fit the per-vertex normals and shape operators at all (false: a scene whose curvature no query reads, such as
    // a tibial insert's for the elastic foundation; then the curvature accessors below must not be called).
    bool fit_curvature = true;
};

// Principal curvatures of the surface at a point (1/m, kappa1 >= kappa2, + convex along the outward normal) and
// the unit direction of kappa1, in the mesh frame.
struct SurfaceCurvature {
    double kappa1 = 0, kappa2 = 0;
    SimTK::Vec3 dir1_M{0};
};

class MeshScene {
public:
    // Per-triangle geometry in double, for exact closest points (Embree's own data is float).
    struct Triangle {
        SimTK::Vec3 a, b, c;  // vertices, m
        SimTK::Vec3 n;        // unit outward normal (counter-clockwise), zero if degenerate
        double maxEdgeSqr;    // square of the longest edge, m^2 (bounds how far the face dips below its vertices)
        double area;          // m^2, 0.5 * |(b - a) x (c - a)|
    };

    // Throws InputError if the mesh is empty or has a vertex index out of range; EmbreeError if Embree fails.
    explicit MeshScene(TriangleMesh mesh, const MeshSceneOptions& options = {});
    ~MeshScene();
    MeshScene(const MeshScene&) = delete;
    MeshScene& operator=(const MeshScene&) = delete;

    const TriangleMesh& mesh() const { return mesh_; }
    int triangleCount() const { return static_cast<int>(tri_.size()); }
    const Triangle& triangle(int t) const { return tri_[t]; }
    const SimTK::Vec3& boundsMin_M() const { return lo_; }
    const SimTK::Vec3& boundsMax_M() const { return hi_; }
    RTCScene embreeScene() const { return scene_; }

    // Topology over welded vertices (vertices at bit-identical positions are one, so unwelded STL soups connect).
    int weldedVertexCount() const { return static_cast<int>(vertexNormal_.size()); }
    const std::array<int, 3>& weldedTriangle(int t) const { return weldedTri_[t]; }
    // Triangles sharing at least one vertex with triangle t (t itself excluded), ascending.
    std::vector<int> neighbours(int t) const;
    const int* neighboursBegin(int t) const { return triNbr_.data() + triNbrStart_[t]; }
    const int* neighboursEnd(int t) const { return triNbr_.data() + triNbrStart_[t + 1]; }

    // Free boundary: a welded vertex is on it when it ends an edge used by exactly one triangle (a closed mesh has
    // none). boundaryMask(t) has bit k set when vertex k of triangle t is on it.
    bool isBoundaryVertex(int v) const { return boundaryVertex_[v] != 0; }
    int boundaryVertexCount() const { return boundaryVertexCount_; }
    unsigned boundaryMask(int t) const { return boundaryMask_[t]; }
    // The free-edge weight at point p_M of triangle t (mesh frame, m): sum_k lambda_k w_k over the barycentric
    // coordinates lambda of p_M projected onto the triangle's plane, w_k = 0 for a vertex on the free boundary and
    // 1 otherwise, clamped to [0, 1]. Continuous over the welded surface, 0 on its free boundary, 1 on every
    // triangle that has no boundary vertex (and everywhere on a closed mesh). Dimensionless.
    double freeEdgeWeight(int t, const SimTK::Vec3& p_M) const {
        const unsigned mask = boundaryMask_[t];
        if (mask == 0) return 1.0;
        if (mask == 7) return 0.0;
        return partialEdgeWeight(t, p_M, mask);
    }

    // Curvature data at welded vertex v: the unit normal of the fitted quadric and the shape operator (3x3
    // symmetric, mesh frame, tangent to the surface: S n = 0), whose eigenvalues in the tangent plane are the
    // principal curvatures (+ convex).
    const SimTK::Vec3& vertexNormal_M(int v) const { return vertexNormal_[v]; }
    const SimTK::SymMat33& vertexShapeOperator_M(int v) const { return vertexShape_[v]; }

    // Principal curvatures at a point of triangle t with barycentric weights w (of vertices a, b, c): the
    // vertices' shape operators interpolated, then restricted to the plane perpendicular to unit normal_M.
    SurfaceCurvature curvatureAt(int t, const SimTK::Vec3& w, const SimTK::Vec3& normal_M) const;
    // The shape operator interpolated at a point of triangle t with barycentric weights w (mesh frame, 1/m).
    // Throws std::logic_error on a scene built without fit_curvature.
    SimTK::SymMat33 shapeOperatorAt(int t, const SimTK::Vec3& w) const;
    bool hasCurvature() const { return !vertexShape_.empty(); }
    // Principal curvatures of shape operator S restricted to the plane perpendicular to unit normal_M.
    static SurfaceCurvature principalCurvatures(const SimTK::SymMat33& S, const SimTK::Vec3& normal_M);

private:
    void weldAndConnect();
    void findBoundary();
    double partialEdgeWeight(int t, const SimTK::Vec3& p_M, unsigned mask) const;
    void fitCurvatures(const MeshSceneOptions& options);
    void buildEmbree();

    TriangleMesh mesh_;
    std::vector<Triangle> tri_;
    std::vector<std::array<int, 3>> weldedTri_;
    std::vector<SimTK::Vec3> weldedPos_;
    std::vector<int> vtStart_, vtTri_;      // welded vertex -> incident triangles (CSR)
    std::vector<int> triNbrStart_, triNbr_;  // triangle -> triangles sharing a vertex (CSR)
    std::vector<unsigned char> boundaryVertex_;  // per welded vertex
    std::vector<unsigned char> boundaryMask_;    // per triangle, bits of its boundary vertices
    int boundaryVertexCount_ = 0;
    std::vector<SimTK::Vec3> vertexNormal_;
    std::vector<SimTK::SymMat33> vertexShape_;
    SimTK::Vec3 lo_{0}, hi_{0};
    RTCScene scene_ = nullptr;
};

}  // namespace trochlea
