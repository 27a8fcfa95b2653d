#include "engine/OsimImport.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <functional>
#include <set>
#include <sstream>

#include "engine/Error.h"
#include "engine/OsimKinematics.h"
#include "engine/OsimMeshFile.h"
#include "engine/Units.h"

namespace trochlea {

using SimTK::Rotation;
using SimTK::Transform;
using SimTK::Vec3;

namespace {

std::string fmt(double v, int precision = 4) {
    std::ostringstream s;
    s.precision(precision);
    s << (v == 0 ? 0.0 : v);
    return s.str();
}

std::string joinNames(const std::vector<std::string>& names) {
    std::string s;
    for (std::size_t i = 0; i < names.size(); ++i) s += (i ? ", " : "") + names[i];
    return s.empty() ? "none" : s;
}

// Body-fixed Z-X-Y angles (qz, qx, qy) of R, the Bushing coordinates' order (knee/KneeCoordinates.h).
Vec3 zxyAngles(const Rotation& R) {
    // R = P Rxyz(q) ~P with P's columns the femur's Z, X, Y axes (knee/KneeCoordinates.cpp).
    const Rotation P(SimTK::Mat33(0, 1, 0, 0, 0, 1, 1, 0, 0), true);
    return (~P * R * P).convertRotationToBodyFixedXYZ();
}

TibiaPose tibiaPoseOf(const Transform& X_FT, Side side) {
    const double s = side == Side::Right ? 1 : -1;
    const Vec3 a = zxyAngles(X_FT.R());
    TibiaPose p;
    p.flexion = -a[0];
    p.adduction = s * a[1];
    p.internal_rotation = s * a[2];
    p.p_FT = X_FT.p();
    return p;
}

PatellaPose patellaPoseOf(const Transform& X_FP, Side side) {
    const double s = side == Side::Right ? 1 : -1;
    const Vec3 a = zxyAngles(X_FP.R());
    PatellaPose p;
    p.flexion = -a[0];
    p.spin = -s * a[1];
    p.tilt = -s * a[2];
    p.p_FP = X_FP.p();
    return p;
}

class Importer {
public:
    Importer(const OsimDocument& doc, const OsimMapping& map) : doc_(doc), map_(map), kin_(doc) {}

    ModelDescription run() {
        m_.source_file = doc_.file;
        m_.name = doc_.model_name.empty() ? std::string("OpenSim model") : doc_.model_name;
        const bool left = map_.femur_body.size() > 2 && map_.femur_body.substr(map_.femur_body.size() - 2) == "_l";
        m_.side = map_.side.value_or(left ? Side::Left : Side::Right);
        knee_[0] = &body(map_.femur_body, "femur");
        knee_[1] = &body(map_.tibia_body, "tibia");
        knee_[2] = &body(map_.patella_body, "patella");
        joints();
        frames();
        owners();
        massAndGravity();
        tibiaPath();
        contact();
        ligaments();
        muscles();
        wrapSurfaces();
        muscleWraps();
        quadriceps();
        markers();
        for (const OsimNote& n : doc_.not_understood)
            m_.import_notes.push_back(n.type + (n.name.empty() ? "" : " '" + n.name + "'") + " (line " +
                                      std::to_string(n.line) + "): " + n.reason);
        return std::move(m_);
    }

private:
    [[noreturn]] void fail(int line, const std::string& key, const std::string& message) const {
        throw InputError(doc_.file, line, key, message);
    }

    const OsimBody& body(const std::string& name, const char* role) const {
        std::vector<std::string> names;
        for (const auto& b : doc_.bodies) {
            if (b.name == name) return b;
            names.push_back(b.name);
        }
        fail(0, "", std::string("no body '") + name + "' to serve as the " + role + " (bodies: " +
                        joinNames(names) + "); name it in the opensim mapping");
    }

    BodyId idOf(int i) const { return static_cast<BodyId>(i); }

    void joints() {
        kneeJoint_ = kin_.jointOfCoordinate(map_.knee_flexion);
        if (!kneeJoint_)
            fail(0, "", "no coordinate '" + map_.knee_flexion + "' for knee flexion; name it in the opensim mapping");
        const auto parent = kin_.place(kneeJoint_->parent_frame, kneeJoint_->name, kneeJoint_->line);
        const auto child = kin_.place(kneeJoint_->child_frame, kneeJoint_->name, kneeJoint_->line);
        if (parent.body != knee_[0] || child.body != knee_[1])
            fail(kneeJoint_->line, kneeJoint_->type + " '" + kneeJoint_->name + "'",
                 "the joint of '" + map_.knee_flexion + "' must join '" + map_.femur_body + "' (parent) to '" +
                     map_.tibia_body + "' (child)");
        if (kneeJoint_->kind == OsimJoint::Kind::Unsupported || kneeJoint_->kind == OsimJoint::Kind::Weld)
            fail(kneeJoint_->line, kneeJoint_->type + " '" + kneeJoint_->name + "'",
                 "the knee joint must be a CustomJoint, PinJoint or SliderJoint, got " + kneeJoint_->type);
        for (const auto& j : doc_.joints)
            if (kin_.place(j.child_frame, j.name, j.line).body == knee_[2]) pfJoint_ = &j;
        if (!pfJoint_) fail(0, "", "no joint has '" + map_.patella_body + "' as its child");
        if (pfJoint_->kind == OsimJoint::Kind::Unsupported)
            fail(pfJoint_->line, pfJoint_->type + " '" + pfJoint_->name + "'",
                 "joint type not supported for the patella (CustomJoint, WeldJoint, PinJoint, SliderJoint are)");
        X_BK_[0] = parent.X_BF;
        X_BK_[1] = child.X_BF;
        X_BK_[2] = kin_.place(pfJoint_->child_frame, pfJoint_->name, pfJoint_->line).X_BF;
        for (const OsimJoint* j : {kneeJoint_, pfJoint_}) {
            std::string coords;
            for (const auto& c : j->coordinates)
                coords += (coords.empty() ? "" : ", ") + c.name + " " + fmt(c.default_value);
            m_.import_summary.push_back("joint " + j->name + " (" + j->type + "): coordinates at their defaults (rad, m): " +
                                        (coords.empty() ? std::string("none") : coords));
        }
    }

    void frames() {
        q0_ = kin_.defaultValues();
        X_G_ = kin_.bodyPoses(q0_);
        for (int i = 0; i < 3; ++i) {
            const auto it = X_G_.find(knee_[i]->path);
            if (it == X_G_.end())
                fail(knee_[i]->line, "Body '" + knee_[i]->name + "'", "the body is not joined to ground");
            X_GK_[i] = it->second * X_BK_[i];
        }
        const char* frameOf[3] = {"the knee joint's parent frame", "the knee joint's child frame",
                                  "the patellofemoral joint's child frame"};
        const std::string paths[3] = {kneeJoint_->parent_frame, kneeJoint_->child_frame, pfJoint_->child_frame};
        for (int i = 0; i < 3; ++i)
            m_.import_summary.push_back(std::string(bodyName(idOf(i))) + " = " + knee_[i]->name + (i ? " (free)" : " (fixed)") +
                                        "; trochlea frame = " + frameOf[i] + " " + paths[i]);
        m_.import_summary.push_back(std::to_string(doc_.bodies.size()) + " bodies, " +
                                    std::to_string(doc_.frames.size()) + " frames, " +
                                    std::to_string(doc_.joints.size()) + " joints, " +
                                    std::to_string(doc_.display_meshes) + " display geometries (not used)");
    }

    // Union of bodies joined by any joint but the knee and patellofemoral ones: each group is welded to the
    // knee body in it.
    void owners() {
        std::map<std::string, std::string> parent;
        std::function<std::string(const std::string&)> root = [&](const std::string& b) -> std::string {
            auto it = parent.find(b);
            if (it == parent.end() || it->second == b) return b;
            return it->second = root(it->second);
        };
        for (const auto& j : doc_.joints) {
            if (&j == kneeJoint_ || &j == pfJoint_) continue;
            const std::string a = root(kin_.place(j.parent_frame, j.name, j.line).body_path);
            const std::string b = root(kin_.place(j.child_frame, j.name, j.line).body_path);
            if (a != b) parent[b] = a;
        }
        for (int i = 0; i < 3; ++i)
            for (int k = 0; k < i; ++k)
                if (root(knee_[i]->path) == root(knee_[k]->path))
                    fail(0, "", std::string("the ") + bodyName(idOf(k)) + " and the " + bodyName(idOf(i)) +
                                    " are joined by joints other than the knee and patellofemoral joints");
        std::vector<std::string> welded[3], ignored;
        for (const auto& b : doc_.bodies) {
            int owner = -1;
            for (int i = 0; i < 3; ++i)
                if (root(b.path) == root(knee_[i]->path)) owner = i;
            if (owner < 0 || !X_G_.count(b.path)) {
                ignored.push_back(b.name);
                continue;
            }
            owner_[b.path] = owner;
            if (&b != knee_[owner]) welded[owner].push_back(b.name);
        }
        if (root("/ground") == root(knee_[0]->path)) owner_["/ground"] = 0;
        for (int i = 0; i < 3; ++i)
            if (!welded[i].empty())
                m_.import_summary.push_back(std::string("welded to the ") + bodyName(idOf(i)) +
                                            " at the default pose: " + joinNames(welded[i]));
        if (!ignored.empty()) m_.import_summary.push_back("ignored (not joined to the knee): " + joinNames(ignored));
    }

    // Transform of a body's frame in its trochlea body frame (welded at the default pose); -1 owner: none.
    int ownerOf(const std::string& bodyPath, Transform& X_KB) const {
        const auto it = owner_.find(bodyPath);
        if (it == owner_.end()) return -1;
        X_KB = ~X_GK_[it->second] * X_G_.at(bodyPath);
        return it->second;
    }

    // A frame path and a point in it -> the owning trochlea body and the station there; false when unowned.
    bool station(const std::string& frame, const Vec3& p, const std::string& what, int line, PathPoint& out,
                 std::string* bodyName = nullptr) const {
        const auto pl = kin_.place(frame, what, line);
        if (bodyName) *bodyName = pl.body ? pl.body->name : "ground";
        Transform X_KB;
        const int k = ownerOf(pl.body_path, X_KB);
        if (k < 0) return false;
        out.body = idOf(k);
        out.station_B = X_KB * (pl.X_BF * p);
        return true;
    }

    Transform placeFrame(const std::string& frame, const std::string& what, int line, int& k) const {
        const auto pl = kin_.place(frame, what, line);
        Transform X_KB;
        k = ownerOf(pl.body_path, X_KB);
        return X_KB * pl.X_BF;
    }

    void massAndGravity() {
        MassProperties* mp[3] = {nullptr, &m_.tibia, &m_.patella};
        for (int i = 1; i < 3; ++i) {
            const OsimBody& b = *knee_[i];
            const Transform X_KB = ~X_BK_[i];
            const SimTK::Mat33 I_B(b.inertia[0], b.inertia[3], b.inertia[4],  //
                                   b.inertia[3], b.inertia[1], b.inertia[5],  //
                                   b.inertia[4], b.inertia[5], b.inertia[2]);
            const SimTK::Mat33 I_K = X_KB.R() * I_B * ~X_KB.R();
            mp[i]->mass_kg = b.mass;
            mp[i]->p_BCom = X_KB * b.mass_center;
            mp[i]->inertia_Bcom_kgm2 = Vec3(I_K(0, 0), I_K(1, 1), I_K(2, 2));
            const double off = std::max({std::abs(I_K(0, 1)), std::abs(I_K(0, 2)), std::abs(I_K(1, 2))});
            if (off > 1e-3 * std::max(1e-12, I_K.trace()))
                m_.import_notes.push_back(b.name + ": products of inertia in the trochlea frame are dropped (" +
                                          fmt(off) + " kg m^2)");
            if (mp[i]->mass_kg <= 0) {
                mp[i]->mass_kg = i == 1 ? 3.5 : 0.035;
                m_.import_notes.push_back(b.name + ": mass is not positive; " + fmt(mp[i]->mass_kg) + " kg is used");
            }
        }
        m_.gravity_F = ~X_GK_[0].R() * doc_.gravity;
        m_.import_notes.push_back("masses of welded bodies are not added to the tibia or patella (the sweep "
                                  "prescribes the tibia)");
    }

    Transform X_FT(double flexionCoordinate) const {
        OsimCoordinateValues q = q0_;
        q[map_.knee_flexion] = flexionCoordinate;
        const auto X = kin_.bodyPoses(q);
        return ~X_GK_[0] * X.at(knee_[1]->path) * X_BK_[1];
    }

    void tibiaPath() {
        const OsimCoordinate& c = *kin_.coordinate(map_.knee_flexion);
        const double lo = std::max(c.range_min, units::deg(-30)), hi = std::min(c.range_max, units::deg(180));
        m_.tibia_path.kind = TibiaPath::Kind::Table;
        const double s = c.name.empty() ? 1 : 1;
        (void)s;
        for (double deg = std::ceil(units::toDeg(lo) - 1e-9); deg <= units::toDeg(hi) + 1e-9; deg += 1) {
            const TibiaPose p = tibiaPoseOf(X_FT(units::deg(deg)), m_.side);
            if (!m_.tibia_path.rows.empty() && !(p.flexion > m_.tibia_path.rows.back().flexion))
                fail(kneeJoint_->line, kneeJoint_->name,
                     "the tibia's flexion does not increase with '" + map_.knee_flexion + "' near " + fmt(deg) +
                         " deg (the table needs it monotonic)");
            m_.tibia_path.rows.push_back(p);
        }
        if (m_.tibia_path.rows.size() < 2)
            fail(c.line, c.name, "the coordinate's range leaves fewer than two table rows");
        const TibiaPose ref = tibiaPoseOf(X_FT(c.default_value), m_.side);
        m_.reference_flexion = std::clamp(ref.flexion, m_.tibia_path.rows.front().flexion,
                                          m_.tibia_path.rows.back().flexion);
        m_.sweep.flexion_from = std::max(m_.sweep.flexion_from, m_.tibia_path.rows.front().flexion);
        m_.sweep.flexion_to = std::min(m_.sweep.flexion_to, m_.tibia_path.rows.back().flexion);
        const TibiaPose& r0 = m_.tibia_path.rows.front();
        const TibiaPose& r1 = m_.tibia_path.rows.back();
        m_.import_summary.push_back(
            "tibia path: table of " + std::to_string(m_.tibia_path.rows.size()) + " rows from " + kneeJoint_->name +
            "'s SpatialTransform, " + map_.knee_flexion + " " + fmt(units::toDeg(lo)) + " to " +
            fmt(units::toDeg(hi)) + " deg in 1 deg steps, the other coordinates at their defaults (tibial " +
            "adduction " + fmt(units::toDeg(r0.adduction)) + ".." + fmt(units::toDeg(r1.adduction)) +
            " deg, internal rotation " + fmt(units::toDeg(r0.internal_rotation)) + ".." +
            fmt(units::toDeg(r1.internal_rotation)) + " deg)");
        const Transform X_FP = ~X_GK_[0] * X_GK_[2];
        m_.patella_initial = patellaPoseOf(X_FP, m_.side);
        m_.import_summary.push_back("starting pose: the model's default coordinates; output columns keep "
                                    "trochlea's conventions (flexion = " + map_.knee_flexion +
                                    " when the knee's rotation1 is -1 x the coordinate about Z)");
    }

    ContactSurfaceDescription surface(const OsimContactMesh& cm) {
        ContactSurfaceDescription s;
        s.name = cm.name;
        int k = -1;
        const Transform X_KM = placeFrame(cm.frame, "Smith2018ContactMesh '" + cm.name + "'", cm.line, k);
        if (k < 0)
            fail(cm.line, "Smith2018ContactMesh '" + cm.name + "'", "the mesh's frame is not on the knee's bodies");
        const Vec3 sf = cm.scale_factors;
        if (std::abs(sf[0] - sf[1]) > 1e-12 || std::abs(sf[0] - sf[2]) > 1e-12 || !(sf[0] > 0))
            fail(cm.line, "Smith2018ContactMesh '" + cm.name + "' > scale_factors",
                 "only equal positive scale factors are supported, got [" + fmt(sf[0]) + " " + fmt(sf[1]) + " " +
                     fmt(sf[2]) + "]");
        s.body = idOf(k);
        s.mesh.kind = MeshSource::Kind::File;
        s.mesh.path = cm.mesh_path;
        s.mesh.unit_to_m = sf[0];
        s.mesh.X_BM = X_KM;
        s.material = {cm.elastic_modulus, cm.poissons_ratio};
        s.thickness = cm.thickness;
        const MeshFilePoints pts = readMeshFilePoints(cm.mesh_path);
        s.triangles = pts.triangles;
        points_[cm.name] = pts;
        if (cm.mesh_name_normalised)
            m_.import_notes.push_back("Smith2018ContactMesh '" + cm.name + "': mesh_file '" + cm.mesh_file +
                                      "' found as " + cm.mesh_path + " (name compared lower-case, spaces as '_')");
        return s;
    }

    const OsimContactMesh* meshAt(const std::string& path) const {
        for (const auto& cm : doc_.contact_meshes)
            if (cm.path == path || cm.name == path.substr(path.find_last_of('/') + 1)) return &cm;
        return nullptr;
    }

    void contact() {
        std::map<std::string, ContactSurfaceDescription> surfaces;
        for (const auto& cm : doc_.contact_meshes) surfaces[cm.name] = surface(cm);
        for (const auto& f : doc_.contact_forces) {
            const OsimContactMesh* c = meshAt(f.casting_mesh);
            const OsimContactMesh* t = meshAt(f.target_mesh);
            if (!c || !t) {
                m_.import_notes.push_back("Smith2018ArticularContactForce '" + f.name + "' (line " +
                                          std::to_string(f.line) + "): its meshes are not Smith2018ContactMeshes "
                                          "of the model; left out");
                continue;
            }
            ContactPairDescription p;
            p.name = f.name;
            p.casting = surfaces.at(c->name);
            p.target = surfaces.at(t->name);
            p.min_proximity = f.min_proximity;
            p.max_proximity = f.max_proximity;
            p.nonlinear = f.nonlinear;
            p.lumped = f.lumped;
            m_.contact_pairs.push_back(p);
        }
        // The tibiofemoral pair becomes the knee's elastic-foundation contact (between the implant meshes below).
        for (const auto& p : m_.contact_pairs) {
            const bool femurTibia = (p.casting.body == BodyId::Femur && p.target.body == BodyId::Tibia) ||
                                    (p.casting.body == BodyId::Tibia && p.target.body == BodyId::Femur);
            if (!femurTibia || m_.tf_contact) continue;
            const ContactSurfaceDescription& fem = p.casting.body == BodyId::Femur ? p.casting : p.target;
            const ContactSurfaceDescription& tib = p.casting.body == BodyId::Tibia ? p.casting : p.target;
            TfContactModel tf;
            tf.youngs_modulus_pa = tib.material.youngs_modulus_pa;
            tf.poisson_ratio = tib.material.poisson_ratio;
            tf.femoral_thickness = fem.thickness;
            tf.insert_thickness = tib.thickness;
            tf.min_proximity = p.min_proximity;
            tf.max_proximity = p.max_proximity;
            tf.nonlinear = p.nonlinear;
            m_.tf_contact = tf;
            if (fem.material.youngs_modulus_pa != tib.material.youngs_modulus_pa ||
                fem.material.poisson_ratio != tib.material.poisson_ratio)
                m_.import_notes.push_back("contact pair '" + p.name + "': the two meshes' materials differ; the "
                                          "lumped layer uses the tibial mesh's E and nu");
            if (!p.lumped)
                m_.import_notes.push_back("contact pair '" + p.name + "': non-lumped layers are treated as lumped");
        }
        // The patellofemoral pair's layer for pf_contact model: mesh (the default PF model stays the Hertz sphere):
        // its two layers' thicknesses summed (the lumped h of Bei & Fregly, also the series stiffness of two equal
        // layers), its rays' max_proximity and its law. E and nu are the button's (patellar_button.material).
        for (const auto& p : m_.contact_pairs) {
            const bool patellaFemur = (p.casting.body == BodyId::Patella && p.target.body == BodyId::Femur) ||
                                      (p.casting.body == BodyId::Femur && p.target.body == BodyId::Patella);
            if (!patellaFemur) continue;
            m_.pf_contact.layer_thickness = p.casting.thickness + p.target.thickness;
            m_.pf_contact.max_proximity = p.max_proximity;
            m_.pf_contact.nonlinear = p.nonlinear;
            m_.import_notes.push_back(
                "contact pair '" + p.name + "': with pf_contact model: mesh the button's layer is the pair's: "
                "thickness " + fmt(units::toMm(m_.pf_contact.layer_thickness)) + " mm (the two meshes' summed), "
                "depths 0 to " + fmt(units::toMm(p.max_proximity)) + " mm, " + (p.nonlinear ? "nonlinear" : "linear") +
                " law, the button mesh's E and nu" +
                (p.casting.material.youngs_modulus_pa != p.target.material.youngs_modulus_pa ||
                         p.casting.material.poisson_ratio != p.target.material.poisson_ratio
                     ? std::string(" (the two meshes' materials differ; OpenSim's lumped layer uses their means)")
                     : std::string()));
            break;
        }
        // The implants: the femoral and patellar meshes of the PF pair, else the first mesh on each body.
        const ContactSurfaceDescription* part[3] = {nullptr, nullptr, nullptr};
        for (const auto& p : m_.contact_pairs)
            for (const auto* s : {&p.casting, &p.target}) {
                const bool pf = (p.casting.body == BodyId::Patella) != (p.target.body == BodyId::Patella);
                if (!part[int(s->body)] && (pf || s->body != BodyId::Femur)) part[int(s->body)] = s;
            }
        for (const auto& [name, s] : surfaces)
            if (!part[int(s.body)]) part[int(s.body)] = &surfaces.at(name);
        if (!part[0]) fail(0, "", "no Smith2018ContactMesh on '" + map_.femur_body + "' for the femoral component");
        if (!part[2]) fail(0, "", "no Smith2018ContactMesh on '" + map_.patella_body + "' for the patellar button");
        m_.femoral_component.builtin.reset();
        m_.femoral_component.mesh = part[0]->mesh;
        m_.femoral_component.material = part[0]->material;
        if (part[1]) {
            m_.tibial_insert.builtin.reset();
            m_.tibial_insert.mesh = part[1]->mesh;
            m_.tibial_insert.material = part[1]->material;
        } else {
            m_.import_notes.push_back("no contact mesh on '" + map_.tibia_body + "': the built-in tibial insert is used");
        }
        m_.patellar_button.builtin.reset();
        m_.patellar_button.mesh = part[2]->mesh;
        m_.patellar_button.material = part[2]->material;
        m_.import_summary.push_back("implants: femoral component " + part[0]->name + ", tibial insert " +
                                    (part[1] ? part[1]->name : std::string("built-in")) + ", patellar button " +
                                    part[2]->name + "; their materials are the contact meshes' (E, nu): the "
                                    "tibiofemoral foundation's, and the PF contact's (the sphere model's Hertz by "
                                    "default, the button's layer with pf_contact model: mesh)");
        m_.import_notes.push_back("trochlear sulcus: found on the femoral component mesh (the groove's deepest "
                                  "point on sections across the trochlea); BOI uses it");
        buttonLandmarks(*part[2]);
    }

    void buttonLandmarks(const ContactSurfaceDescription& button) {
        const MeshFilePoints& pts = points_.at(button.name);
        if (pts.vertices.empty()) {
            m_.import_notes.push_back("patellar button mesh format not read here: medial/lateral edge landmarks "
                                      "are at +/- 20 mm");
            m_.landmarks[2]["medial_edge"] = Vec3(0, 0, m_.side == Side::Right ? -0.02 : 0.02);
            m_.landmarks[2]["lateral_edge"] = Vec3(0, 0, m_.side == Side::Right ? 0.02 : -0.02);
            return;
        }
        const double lateral = m_.side == Side::Right ? 1 : -1;
        Vec3 lo(SimTK::Infinity), hi(-SimTK::Infinity), med(0), lat(0);
        double best_med = SimTK::Infinity, best_lat = -SimTK::Infinity;
        for (const Vec3& v : pts.vertices) {
            const Vec3 p = button.mesh.X_BM * (v * button.mesh.unit_to_m);
            for (int i = 0; i < 3; ++i) lo[i] = std::min(lo[i], p[i]), hi[i] = std::max(hi[i], p[i]);
            const double z = lateral * p[2];
            if (z < best_med) best_med = z, med = p;
            if (z > best_lat) best_lat = z, lat = p;
        }
        m_.landmarks[2]["medial_edge"] = med;
        m_.landmarks[2]["lateral_edge"] = lat;
        m_.patellar_button.p_B_base_centre = 0.5 * (lo + hi);
        m_.import_notes.push_back("patellar medial/lateral edges: the button mesh's medial-most and lateral-most "
                                  "vertices in the patella frame; button base centre (placement pivot): the centre "
                                  "of its bounding box");
    }

    // Path points -> trochlea stations; false (with a note) when a point is on a body outside the knee.
    bool path(const std::string& kind, const std::string& name, int line, const OsimPath& in,
              std::vector<PathPoint>& out, std::set<int>& owners) {
        std::vector<std::string> welded;
        for (const auto& pt : in.points) {
            PathPoint p;
            std::string bodyName;
            if (!station(pt.frame, pt.location, kind + " '" + name + "' > " + pt.name, pt.line, p, &bodyName)) {
                m_.import_notes.push_back(kind + " '" + name + "' (line " + std::to_string(line) +
                                          "): path point '" + pt.name + "' on " + bodyName +
                                          ", which is not joined to the knee; left out");
                return false;
            }
            if (bodyName != knee_[int(p.body)]->name) welded.push_back(pt.name + " on " + bodyName);
            owners.insert(int(p.body));
            out.push_back(p);
        }
        if (!welded.empty() && kind != "muscle")
            m_.import_notes.push_back(kind + " '" + name + "': path points welded to the knee bodies at the default "
                                      "pose: " + joinNames(welded));
        return true;
    }

    void useWraps(const std::string& name, const std::vector<std::string>& wraps) {
        for (const auto& w : wraps) wrapUsers_[w].push_back(name);
    }

    void ligaments() {
        for (const auto& l : doc_.ligaments) {
            if (!l.applies_force) {
                m_.import_notes.push_back("Blankevoort1991Ligament '" + l.name + "': appliesForce is false; left out");
                continue;
            }
            BundleDescription b;
            b.name = l.name;
            b.group = ligamentGroupOf(l.name);
            b.law = BundleDescription::Law::Blankevoort;
            std::set<int> owners;
            if (!path("Blankevoort1991Ligament", l.name, l.line, l.path, b.path, owners)) continue;
            if (b.path.size() < 2 || owners.size() < 2) {
                m_.import_notes.push_back("Blankevoort1991Ligament '" + l.name + "': its path does not span two knee "
                                          "bodies; left out");
                continue;
            }
            b.stiffness = l.linear_stiffness;
            b.slack_length_m = l.slack_length;
            b.transition_strain = l.transition_strain;
            b.damping = l.damping;
            b.wrap_surfaces = l.path.wrap_objects;
            useWraps(l.name, l.path.wrap_objects);
            m_.bundles.push_back(b);
        }
        m_.import_notes.push_back("ligament groups from the bundle names (trailing number and side removed); PT is "
                                  "the patellar_tendon group, mPFL/lPFL are MPFL/LPFL");
    }

    void muscles() {
        int other = 0;
        for (const auto& mu : doc_.muscles) {
            MuscleDescription d;
            std::set<int> owners;
            std::vector<PathPoint> pts;
            // Crossing test first, quietly: a muscle off the knee is not worth a note per point.
            bool allOwned = true;
            for (const auto& pt : mu.path.points) {
                PathPoint p;
                if (station(pt.frame, pt.location, mu.name, pt.line, p)) owners.insert(int(p.body));
                else allOwned = false;
            }
            const bool crosses = owners.count(0) && (owners.count(1) || owners.count(2));
            if (!crosses) {
                ++other;
                continue;
            }
            owners.clear();
            if (!allOwned || !path("muscle", mu.name, mu.line, mu.path, d.path, owners)) continue;
            if (!mu.applies_force)
                m_.import_notes.push_back(mu.type + " '" + mu.name + "': appliesForce is false (imported anyway)");
            d.name = mu.name;
            d.type = mu.type;
            d.wrap_surfaces = mu.path.wrap_objects;
            d.max_isometric_force = mu.max_isometric_force;
            d.optimal_fiber_length = mu.optimal_fiber_length;
            d.tendon_slack_length = mu.tendon_slack_length;
            d.pennation_angle_at_optimal = mu.pennation_angle_at_optimal;
            useWraps(mu.name, mu.path.wrap_objects);
            m_.muscles.push_back(d);
        }
        m_.import_summary.push_back(std::to_string(m_.muscles.size()) + " muscles cross the knee (imported as Hill-type "
                                    "muscles, which the squat drives); " + std::to_string(other) + " do not (ignored); points on the "
                                    "pelvis or foot are welded to the femur or tibia at the default pose");
    }

    void wrapSurfaces() {
        for (const auto& [name, users] : wrapUsers_) {
            const auto it = std::find_if(doc_.wrap_objects.begin(), doc_.wrap_objects.end(),
                                         [&](const OsimWrapObject& w) { return w.name == name; });
            if (it == doc_.wrap_objects.end()) {
                m_.import_notes.push_back("wrap object '" + name + "' used by " + joinNames(users) +
                                          " is not defined (or not understood); left out");
                continue;
            }
            int k = -1;
            const Transform X_KF = placeFrame(it->frame, "wrap object '" + name + "'", it->line, k);
            if (k < 0) {
                m_.import_notes.push_back("wrap object '" + name + "' is on a body outside the knee; left out");
                continue;
            }
            WrapSurfaceDescription w;
            w.name = name;
            w.kind = it->kind == OsimWrapObject::Kind::Cylinder ? WrapSurfaceDescription::Kind::Cylinder
                                                                : WrapSurfaceDescription::Kind::Ellipsoid;
            w.body = idOf(k);
            w.X_BW = X_KF * it->X_FW;
            w.radii = it->dimensions;
            w.radius = it->radius;
            w.length = it->length;
            w.quadrant = it->quadrant;
            w.used_by = users;
            m_.wrap_surfaces.push_back(w);
        }
        m_.import_notes.push_back(std::to_string(m_.wrap_surfaces.size()) + " wrap surfaces imported; ligament and "
                                  "muscle paths are straight lines between their points until wrapping exists "
                                  "(the sweep's quadriceps line wraps as stated below)");
    }

    // The side a cylinder's quadrant ("x", "+x", "-y", ...) keeps a wrapping path on, in the body frame; zero for
    // "all" and the axial "z" (no choice of the way around).
    static Vec3 quadrantSide(const WrapSurfaceDescription& w) {
        std::string qn = w.quadrant;
        double sign = 1;
        if (!qn.empty() && (qn[0] == '+' || qn[0] == '-')) {
            sign = qn[0] == '-' ? -1 : 1;
            qn = qn.substr(1);
        }
        if (qn == "x" || qn == "X") return sign * w.X_BW.R().x().asVec3();
        if (qn == "y" || qn == "Y") return sign * w.X_BW.R().y().asVec3();
        return Vec3(0);
    }

    // Each muscle wraps over the first femoral cylinder of its path's wrap list (every segment may wrap, on the
    // cylinder's quadrant side); other wrap objects (ellipsoids, cylinders on the tibia) are left out.
    void muscleWraps() {
        std::vector<std::string> wrapped;
        for (MuscleDescription& mu : m_.muscles)
            for (const std::string& name : mu.wrap_surfaces) {
                const auto w = std::find_if(m_.wrap_surfaces.begin(), m_.wrap_surfaces.end(),
                                            [&](const WrapSurfaceDescription& x) { return x.name == name; });
                if (w == m_.wrap_surfaces.end() || w->kind != WrapSurfaceDescription::Kind::Cylinder ||
                    w->body != BodyId::Femur)
                    continue;
                mu.wrap_cylinder = FemoralWrapCylinder{w->X_BW.p(), w->X_BW.R().z().asVec3(), w->radius,
                                                       quadrantSide(*w)};
                wrapped.push_back(mu.name + " over " + w->name);
                break;
            }
        if (!wrapped.empty())
            m_.import_summary.push_back("muscles wrapping over a femoral cylinder (its quadrant's side): " +
                                        joinNames(wrapped));
    }

    void quadriceps() {
        std::vector<const MuscleDescription*> chosen;
        for (const auto& mu : m_.muscles)
            if (mu.name == map_.quadriceps_muscle) chosen.push_back(&mu);
        if (chosen.empty())
            for (const auto& mu : m_.muscles)
                if (mu.name.rfind("vas", 0) == 0) chosen.push_back(&mu);
        QuadricepsLoad& q = m_.quadriceps;
        q.force_N = map_.quadriceps_force_N;
        Vec3 ins(0), org(0);
        std::vector<std::string> names;
        for (const MuscleDescription* mu : chosen) {
            const auto p = std::find_if(mu->path.begin(), mu->path.end(),
                                        [](const PathPoint& x) { return x.body == BodyId::Patella; });
            if (p == mu->path.end() || p == mu->path.begin() || (p - 1)->body != BodyId::Femur) continue;
            ins += p->station_B;
            org += (p - 1)->station_B;
            names.push_back(mu->name);
        }
        if (names.empty())
            fail(0, "", "no muscle runs from the femur to the patella for the quadriceps line (looked for '" +
                            map_.quadriceps_muscle + "', then the vasti)");
        q.p_P_insertion = ins / double(names.size());
        q.p_F_origin = org / double(names.size());
        q.line = QuadricepsLoad::Line::TowardFemurPoint;
        std::string wrapText = "no wrap";
        for (const auto& w : m_.wrap_surfaces)
            if (names.size() == 1 && w.kind == WrapSurfaceDescription::Kind::Cylinder && w.body == BodyId::Femur &&
                std::find(w.used_by.begin(), w.used_by.end(), names[0]) != w.used_by.end()) {
                q.wrap = true;
                q.wrap_centre_F = w.X_BW.p();
                q.wrap_axis_F = w.X_BW.R().z().asVec3();
                q.wrap_radius = w.radius;
                q.wrap_side_F = quadrantSide(w);
                wrapText = "wrapping over " + w.name + " (radius " + fmt(units::toMm(w.radius)) + " mm; its quadrant '" +
                           w.quadrant + "' " +
                           (q.wrap_side_F.normSqr() > 0 ? "chooses the way around: the side of the wrap frame's " +
                                                              w.quadrant + " axis)"
                                                        : "does not choose the way around: the shorter one)");
            }
        m_.import_summary.push_back("quadriceps load for the sweep: " + fmt(q.force_N) + " N from the patella toward "
                                    "the last femoral path point of " + joinNames(names) + ", " + wrapText);
    }

    void markers() {
        int n = 0;
        for (const auto& mk : doc_.markers) {
            const auto pl = kin_.place(mk.frame, "Marker '" + mk.name + "'", mk.line);
            for (int i = 0; i < 3; ++i)
                if (pl.body == knee_[i]) {
                    m_.landmarks[i][mk.name] = ~X_BK_[i] * (pl.X_BF * mk.location);
                    ++n;
                }
        }
        if (!doc_.markers.empty())
            m_.import_summary.push_back(std::to_string(n) + " of " + std::to_string(doc_.markers.size()) +
                                        " markers are on the knee bodies and became landmarks");
    }

    const OsimDocument& doc_;
    OsimMapping map_;
    OsimKinematics kin_;
    ModelDescription m_;
    const OsimBody* knee_[3] = {nullptr, nullptr, nullptr};
    const OsimJoint* kneeJoint_ = nullptr;
    const OsimJoint* pfJoint_ = nullptr;
    Transform X_BK_[3];  // trochlea frame in its OpenSim body
    Transform X_GK_[3];  // trochlea frames in ground at the default pose
    OsimCoordinateValues q0_;
    std::map<std::string, Transform> X_G_;
    std::map<std::string, int> owner_;
    std::map<std::string, MeshFilePoints> points_;
    std::map<std::string, std::vector<std::string>> wrapUsers_;
};

}  // namespace

std::string ligamentGroupOf(const std::string& name) {
    std::string g = name;
    while (!g.empty() && std::isdigit(static_cast<unsigned char>(g.back()))) g.pop_back();
    if (g.size() > 2 && (g.substr(g.size() - 2) == "_r" || g.substr(g.size() - 2) == "_l")) g.resize(g.size() - 2);
    while (!g.empty() && (g.back() == '_' || g.back() == '-')) g.pop_back();
    if (g.empty()) g = name;
    std::string lower = g;
    for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (lower == "pt") return "patellar_tendon";
    if (lower == "mpfl") return "MPFL";
    if (lower == "lpfl") return "LPFL";
    return g;
}

ModelDescription importOsimDocument(const OsimDocument& doc, const OsimMapping& mapping) {
    return Importer(doc, mapping).run();
}

ModelDescription importOsimModel(const std::string& path, const OsimMapping& mapping) {
    return importOsimDocument(readOsimDocument(path), mapping);
}

}  // namespace trochlea
