// Instance flattening against placements derived by hand (language reference §0 and §16.3).
#include "engine/scene/flatten.h"

#include <gtest/gtest.h>

namespace mirage {
namespace {

struct Scene {
    SourceFiles files;
    Diagnostics diags{files};
    Database db;

    Instance& instance(const std::string& name, const std::string& item, const Matrix4& t) {
        auto i = std::make_unique<Instance>();
        i->name = name;
        i->item = item;
        i->transform = t;
        i->transform_given = true;
        Instance& ref = *i;
        db.insert(std::move(i));
        return ref;
    }
    InstGroup& group(const std::string& name, std::vector<std::string> members) {
        auto g = std::make_unique<InstGroup>();
        g->name = name;
        g->members = std::move(members);
        InstGroup& ref = *g;
        db.insert(std::move(g));
        return ref;
    }
    template <class T> T& element(const std::string& name) {
        auto e = std::make_unique<T>();
        e->name = name;
        T& ref = *e;
        db.insert(std::move(e));
        return ref;
    }
    RenderJob job() {
        RenderJob j;
        j.root = "root";
        j.camera_instance = "cam_i";
        j.options = "opt";
        return j;
    }
};

TEST(Flatten, InstanceTransformIsWorldToObject) {
    Scene s;
    s.element<Options>("opt");
    s.element<Camera>("cam");
    s.element<Object>("box");
    // The camera sits at world z = +10: its instance carries the view matrix translation(0,0,-10).
    s.instance("cam_i", "cam", translation(0, 0, -10));
    // The box's origin is at world (1,2,3): the file carries the inverse, translation(-1,-2,-3).
    s.instance("box_i", "box", translation(-1, -2, -3));
    s.group("root", {"cam_i", "box_i"});
    FlatScene flat;
    ASSERT_TRUE(flatten(s.db, s.job(), FlattenPolicy{}, s.diags, flat));
    ASSERT_EQ(flat.objects.size(), 1u);
    Vec3 origin = transform_point({0, 0, 0}, flat.objects[0].local_to_world);
    EXPECT_DOUBLE_EQ(origin.x, 1);
    EXPECT_DOUBLE_EQ(origin.y, 2);
    EXPECT_DOUBLE_EQ(origin.z, 3);
    Vec3 eye = transform_point({0, 0, 0}, flat.camera_placement.local_to_world);
    EXPECT_DOUBLE_EQ(eye.z, 10);
    // A world point in front of the camera lands on the camera's -z axis.
    Vec3 c = transform_point({0, 0, 4}, flat.camera_placement.world_to_local);
    EXPECT_DOUBLE_EQ(c.z, -6);
}

// An object's own `transform` (mi1, camera-space scenes) is the innermost factor of its
// placement; its direction is a policy because no source confirms it.
TEST(Flatten, ObjectTransformFollowsThePolicy) {
    struct Case {
        ObjectTransform mode;
        double x;  // where the object's origin lands in world space
    };
    // The instance puts the object's space at world x = +1 (its transform is translation(-1)); the
    // object's own matrix is translation(-4): read world -> object it moves the origin to +4 more.
    for (const Case& c : {Case{ObjectTransform::world_to_object, 5}, Case{ObjectTransform::object_to_world, -3},
                          Case{ObjectTransform::ignore, 1}}) {
        Scene s;
        s.element<Options>("opt");
        s.element<Camera>("cam");
        s.element<Object>("box").transform = translation(-4, 0, 0);
        s.instance("cam_i", "cam", Matrix4::identity());
        s.instance("box_i", "box", translation(-1, 0, 0));
        s.group("root", {"cam_i", "box_i"});
        FlatScene flat;
        FlattenPolicy policy;
        policy.object_transform = c.mode;
        ASSERT_TRUE(flatten(s.db, s.job(), policy, s.diags, flat));
        ASSERT_EQ(flat.objects.size(), 1u);
        const Vec3 origin = transform_point({0, 0, 0}, flat.objects[0].local_to_world);
        EXPECT_DOUBLE_EQ(origin.x, c.x) << int(c.mode);
        const Vec3 back = transform_point(origin, flat.objects[0].world_to_local);
        EXPECT_NEAR(back.x, 0, 1e-12) << int(c.mode);
    }
}

TEST(Flatten, SingularObjectTransformIsWarnedAndNotApplied) {
    Scene s;
    s.element<Options>("opt");
    s.element<Camera>("cam");
    Matrix4 flat_z = Matrix4::identity();
    flat_z.m[10] = 0;
    s.element<Object>("box").transform = flat_z;
    s.instance("cam_i", "cam", Matrix4::identity());
    s.instance("box_i", "box", translation(-1, 0, 0));
    s.group("root", {"cam_i", "box_i"});
    FlatScene flat;
    ASSERT_TRUE(flatten(s.db, s.job(), FlattenPolicy{}, s.diags, flat));
    ASSERT_EQ(flat.objects.size(), 1u);
    EXPECT_DOUBLE_EQ(transform_point({0, 0, 0}, flat.objects[0].local_to_world).x, 1);
    EXPECT_EQ(s.diags.warning_count(), 1u);
}

TEST(Flatten, NestedInstancesCompose) {
    Scene s;
    s.element<Options>("opt");
    s.element<Camera>("cam");
    s.element<Object>("leaf");
    s.instance("cam_i", "cam", Matrix4{});
    // Group placed at world (10,0,0); leaf placed at (0,5,0) inside the group; a uniform scale 2
    // on the group: world = (p * 1 + (0,5,0)) * 2 + (10,0,0).
    Matrix4 group_to_world = translation(10, 0, 0);
    group_to_world(0, 0) = group_to_world(1, 1) = group_to_world(2, 2) = 2;
    Matrix4 world_to_group;
    ASSERT_TRUE(invert(group_to_world, world_to_group));
    s.instance("leaf_i", "leaf", translation(0, -5, 0));
    s.group("sub", {"leaf_i"});
    s.instance("sub_i", "sub", world_to_group);
    s.group("root", {"cam_i", "sub_i"});
    FlatScene flat;
    ASSERT_TRUE(flatten(s.db, s.job(), FlattenPolicy{}, s.diags, flat));
    ASSERT_EQ(flat.objects.size(), 1u);
    Vec3 p = transform_point({1, 0, 0}, flat.objects[0].local_to_world);
    EXPECT_NEAR(p.x, 12, 1e-12);  // (1 + 0) * 2 + 10
    EXPECT_NEAR(p.y, 10, 1e-12);  // (0 + 5) * 2
    EXPECT_NEAR(p.z, 0, 1e-12);
    ASSERT_EQ(flat.objects[0].path.size(), 2u);
    EXPECT_EQ(flat.objects[0].path[0], "sub_i");
}

TEST(Flatten, NearestInstanceFlagWinsAndOverrideMaterialWinsFromAbove) {
    Scene s;
    s.element<Options>("opt");
    s.element<Camera>("cam");
    Object& o = s.element<Object>("o");
    o.flags.shadow = 3;
    s.instance("cam_i", "cam", Matrix4{});
    Instance& leaf = s.instance("o_i", "o", Matrix4{});
    leaf.flags.visible = 1;  // off
    leaf.materials = {"leaf_mtl"};
    s.group("sub", {"o_i"});
    Instance& upper = s.instance("sub_i", "sub", Matrix4{});
    upper.flags.visible = 2;   // on, but the leaf's own setting is nearer
    upper.flags.shadow = 12;   // force off cast and receive
    upper.materials = {"upper_mtl"};
    upper.material_override = true;
    s.group("root", {"cam_i", "sub_i"});
    FlatScene flat;
    ASSERT_TRUE(flatten(s.db, s.job(), FlattenPolicy{}, s.diags, flat));
    ASSERT_EQ(flat.objects.size(), 1u);
    EXPECT_FALSE(flat.objects[0].flags.visible);
    EXPECT_EQ(flat.objects[0].flags.shadow, 0);
    ASSERT_EQ(flat.objects[0].materials.size(), 1u);
    EXPECT_EQ(flat.objects[0].materials[0], "upper_mtl");
}

TEST(Flatten, UnsetFlagsFollowThePolicy) {
    for (bool on : {false, true}) {
        Scene s;
        s.element<Options>("opt");
        s.element<Camera>("cam");
        s.element<Object>("o");
        s.instance("cam_i", "cam", Matrix4{});
        s.instance("o_i", "o", Matrix4{});
        s.group("root", {"cam_i", "o_i"});
        FlatScene flat;
        FlattenPolicy policy;
        policy.unset_flags_on = on;
        ASSERT_TRUE(flatten(s.db, s.job(), policy, s.diags, flat));
        EXPECT_EQ(flat.objects[0].flags.visible, on);
        EXPECT_EQ(flat.objects[0].flags.shadow, on ? 3 : 0);
    }
}

TEST(Flatten, CyclesAndMissingCameraAreErrors) {
    Scene s;
    s.element<Options>("opt");
    s.element<Camera>("cam");
    s.instance("loop_i", "root", Matrix4{});
    s.group("root", {"loop_i"});
    FlatScene flat;
    EXPECT_FALSE(flatten(s.db, s.job(), FlattenPolicy{}, s.diags, flat));
    bool cycle = false, camera = false;
    for (const auto& d : s.diags.all()) {
        cycle = cycle || d.id == "instance-cycle";
        camera = camera || d.id == "camera-not-in-scene";
    }
    EXPECT_TRUE(cycle);
    EXPECT_TRUE(camera);
}

TEST(Flatten, HiddenInstancesRemoveTheirSubtree) {
    Scene s;
    s.element<Options>("opt");
    s.element<Camera>("cam");
    s.element<Object>("o");
    s.instance("cam_i", "cam", Matrix4{});
    s.instance("o_i", "o", Matrix4{});
    s.group("sub", {"o_i"});
    s.instance("sub_i", "sub", Matrix4{}).hide = true;
    s.group("root", {"cam_i", "sub_i"});
    FlatScene flat;
    ASSERT_TRUE(flatten(s.db, s.job(), FlattenPolicy{}, s.diags, flat));
    EXPECT_TRUE(flat.objects.empty());
}

TEST(Flatten, MotionTransformsComposeDownTheTree) {
    Scene s;
    s.element<Options>("opt");
    s.element<Camera>("cam");
    s.element<Object>("o");
    s.instance("cam_i", "cam", Matrix4{});
    // The leaf moves from x = 1 (open) to x = 1.5 (close) inside a group placed at y = 5.
    Instance& leaf = s.instance("o_i", "o", translation(-1, 0, 0));
    leaf.motion_transform = translation(-1.5, 0, 0);
    s.group("sub", {"o_i"});
    s.instance("sub_i", "sub", translation(0, -5, 0));
    s.group("root", {"cam_i", "sub_i"});
    FlatScene flat;
    ASSERT_TRUE(flatten(s.db, s.job(), FlattenPolicy{}, s.diags, flat));
    ASSERT_TRUE(flat.objects[0].motion_world_to_local.has_value());
    Matrix4 close_l2w;
    ASSERT_TRUE(invert(*flat.objects[0].motion_world_to_local, close_l2w));
    Vec3 open = transform_point({0, 0, 0}, flat.objects[0].local_to_world);
    Vec3 close = transform_point({0, 0, 0}, close_l2w);
    EXPECT_DOUBLE_EQ(open.x, 1);
    EXPECT_DOUBLE_EQ(open.y, 5);
    EXPECT_DOUBLE_EQ(close.x, 1.5);
    EXPECT_DOUBLE_EQ(close.y, 5);
    // `motion off` higher up switches motion off for the subtree.
    s.db.find_as<Instance>("sub_i", ElementKind::instance)->motion_off = true;
    ASSERT_TRUE(flatten(s.db, s.job(), FlattenPolicy{}, s.diags, flat));
    EXPECT_FALSE(flat.objects[0].motion_world_to_local.has_value());
}

TEST(Flatten, SingularTransformWarnsAndUsesIdentity) {
    Scene s;
    s.element<Options>("opt");
    s.element<Camera>("cam");
    s.element<Object>("o");
    s.instance("cam_i", "cam", Matrix4{});
    Matrix4 flat_z;
    flat_z(2, 2) = 0;
    s.instance("o_i", "o", flat_z);
    s.group("root", {"cam_i", "o_i"});
    FlatScene flat;
    ASSERT_TRUE(flatten(s.db, s.job(), FlattenPolicy{}, s.diags, flat));
    EXPECT_TRUE(flat.objects[0].local_to_world.is_identity());
    ASSERT_EQ(s.diags.warning_count(), 1u);
    EXPECT_EQ(s.diags.all()[0].id, "singular-matrix");
}

}  // namespace
}  // namespace mirage
