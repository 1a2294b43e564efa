/* The shader test kit from C99, as a shader author uses it: mirage_testkit.h and shader.h only.
 * Expected values are derived by hand from the base shaders' definitions (plugins/base/src). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <shader.h>
#include <mirage_testkit.h>

static int failures = 0;

#define CHECK(cond)                                                     \
    do {                                                                \
        if (!(cond)) {                                                  \
            fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #cond); \
            ++failures;                                                 \
        }                                                               \
    } while (0)
#define CHECK_NEAR(a, b) CHECK(fabs((double)(a) - (double)(b)) < 1e-5)

static const char *kPrelude = "link \"base.so\"\n$include <base.mi>\n";

static miVector vec(float x, float y, float z) {
    miVector v;
    v.x = x;
    v.y = y;
    v.z = z;
    return v;
}

/* mib_illum_lambert under a point light at the origin, hit at (0, 0, -5) facing it (the eye at (0, 0, -1) is on the
 * light's side): the light
 * is 1 unit of colour at n.l = 1, so the result is the diffuse colour; tilting the normal by
 * 60 degrees halves it (n.l = cos 60). */
static void lambert(void) {
    char text[1024];
    mtk_kit *kit = mtk_new();
    miColor c;
    miState *s;
    snprintf(text, sizeof text, "%s%s", kPrelude,
             "light \"l\" \"mib_light_point\" (\"color\" 1 1 1) origin 0 0 0 end light\n"
             "instance \"li\" \"l\" end instance\n"
             "material \"m\" \"mib_illum_lambert\" (\"diffuse\" 0.5 0.25 0.125, \"lights\" [\"li\"]) end material\n");
    if (!mtk_load(kit, text)) {
        fprintf(stderr, "load failed:\n%s", mtk_diagnostics(kit));
        ++failures;
        mtk_free(kit);
        return;
    }
    CHECK(mtk_tag(kit, "m") != 0);
    CHECK(mtk_tag(kit, "nothing") == 0);
    s = mtk_hit(kit, vec(0, 0, -5), vec(0, 0, 1), vec(0, 0, -1));
    CHECK(s != NULL && s == mtk_state(kit));
    CHECK(s->type == miRAY_EYE);
    CHECK_NEAR(s->dist, 4);
    CHECK(mtk_call_material(kit, "m", &c));
    CHECK_NEAR(c.r, 0.5);
    CHECK_NEAR(c.g, 0.25);
    CHECK_NEAR(c.b, 0.125);
    /* Normal tilted 60 degrees about x: n = (0, sin 60, cos 60). */
    mtk_hit(kit, vec(0, 0, -5), vec(0, (float)sin(3.14159265358979323846 / 3), (float)cos(3.14159265358979323846 / 3)), vec(0, 0, -1));
    CHECK(mtk_call_material(kit, "m", &c));
    CHECK_NEAR(c.r, 0.25);
    CHECK_NEAR(c.g, 0.125);
    /* No such material. */
    CHECK(!mtk_call_material(kit, "nothing", &c));
    mtk_free(kit);
}

/* Texture shaders with texture coordinates: mib_texture_vector (select 0: texture space 0)
 * returns tex_list[0]; mib_color_average of a constant; a scalar result. */
static void textures(void) {
    char text[1024];
    mtk_kit *kit = mtk_new();
    miVector v;
    miColor c;
    snprintf(text, sizeof text, "%s%s", kPrelude,
             "shader \"uv\" \"mib_texture_vector\" (\"select\" 0, \"selspace\" 0)\n"
             "shader \"avg\" \"mib_color_average\" (\"input\" 0.3 0.6 0.9 1, \"factor\" 2)\n");
    CHECK(mtk_load(kit, text));
    mtk_hit(kit, vec(0, 0, -5), vec(0, 0, 1), vec(0, 0, 0));
    mtk_set_texture(kit, 0, vec(0.25f, 0.75f, 0));
    CHECK(mtk_call_vector(kit, "uv", &v));
    CHECK_NEAR(v.x, 0.25);
    CHECK_NEAR(v.y, 0.75);
    CHECK_NEAR(v.z, 0);
    /* (0.3 + 0.6 + 0.9) / 3 * 2 = 1.2 */
    CHECK(mtk_call_color(kit, "avg", &c));
    CHECK_NEAR(c.r, 1.2);
    CHECK_NEAR(c.a, 1.2);
    mtk_set_ray_type(kit, miRAY_REFLECT);
    CHECK(mtk_state(kit)->type == miRAY_REFLECT);
    mtk_free(kit);
}

/* A bad text: mtk_load fails and says why, with the stable id. */
static void diagnostics(void) {
    char text[512];
    mtk_kit *kit = mtk_new();
    snprintf(text, sizeof text, "%s%s", kPrelude,
             "material \"m\" \"mib_illum_lambert\" (\"diffuse\" \"red\") end material\n");
    CHECK(!mtk_load(kit, text));
    CHECK(strstr(mtk_diagnostics(kit), "[type-mismatch]") != NULL);
    CHECK(strstr(mtk_diagnostics(kit), "testkit.mi:3:") != NULL);
    CHECK(mtk_hit(kit, vec(0, 0, 0), vec(0, 0, 1), vec(0, 0, 1)) == NULL);
    mtk_free(kit);
}

/* Messages are captured: the host's mi_info, called here as a shader would. */
static void messages(void) {
    mtk_kit *kit = mtk_new();
    int before;
    CHECK(mtk_load(kit, kPrelude));
    before = mtk_log_count(kit);
    mi_info("testkit says %d", 42);
    CHECK(mtk_log_count(kit) == before + 1);
    CHECK(mtk_log_line(kit, before) != NULL && strstr(mtk_log_line(kit, before), "testkit says 42") != NULL);
    CHECK(mtk_log_line(kit, before + 1) == NULL);
    CHECK(mtk_log_line(kit, -1) == NULL);
    mtk_free(kit);
}

int main(void) {
    CHECK(mtk_version() == MTK_VERSION);
    lambert();
    textures();
    diagnostics();
    messages();
    if (failures) fprintf(stderr, "%d check(s) failed\n", failures);
    else printf("testkit_c_test: all checks passed\n");
    return failures ? 1 : 0;
}
