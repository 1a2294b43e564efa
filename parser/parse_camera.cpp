// `options`, `camera`, and the mi1 `frame N ... view ... end view ... end frame` blocks, whose view
// holds both camera and rendering items.
#include <algorithm>
#include <cstring>

#include "parser/parser.h"

namespace mirage {

namespace {

// The option statements: the key words, then the argument pattern.
//   b boolean   i integer   f number   c colour (3 numbers, optional 4th)   s string   m 16 numbers
//   k(a|b) one of these keywords   x|y either form   ?x optional   fn shader list   - nothing
struct OptionForm {
    const char* key;
    const char* args;
};

const OptionForm kOptionForms[] = {
    {"shadow", "k(on|off|sort|segments|true|false) ?b"},
    {"trace depth", "i ?i ?i"},
    {"trace", "b"},
    {"scanline", "k(on|off|rast|rapid|opengl|true|false)"},
    {"hardware samples", "i i"},
    {"hardware", "k(on|off|all|force|cg|native|fast|true|false) ?k(force|cg|native|fast|all)"},
    {"lens", "b"},
    {"volume", "b"},
    {"geometry", "b"},
    {"displace presample", "b"},
    {"displace", "b"},
    {"output", "b"},
    {"merge", "b"},
    {"hair", "b"},
    {"pass", "b"},
    {"autovolume", "b"},
    {"photon autovolume", "b"},
    {"filter", "k(box|triangle|gauss|mitchell|lanczos|clip) ?k(mitchell|lanczos) ?f ?f"},
    {"face", "k(front|back|both)"},
    {"field", "k(off|even|odd)"},
    {"samplelock", "b"},
    {"jitter", "f"},
    {"shutter", "f ?f"},
    {"motion steps", "i"},
    {"motion", "b"},
    {"time contrast", "f f f ?f"},
    {"contrast", "f f f ?f"},
    {"samples collect", "i"},
    {"samples motion", "i"},
    {"samples", "i ?i ?i ?i"},
    {"shading samples", "f"},
    {"min samples", "i"},
    {"max samples", "i"},
    {"task size", "i"},
    {"bsp size", "i"},
    {"bsp depth", "i"},
    {"bsp memory", "i"},
    {"bsp shadow", "b"},
    {"grid size", "f"},
    {"grid resolution", "i ?i ?i"},
    {"grid depth", "i"},
    {"acceleration", "k(bsp|bsp2|large|grid|raycl|ray|spatial) ?k(bsp|classification|subdivision)"},
    {"subdivision memory", "i"},
    {"subdivision", "i ?i"},
    {"max size", "i"},
    {"max depth", "i"},
    {"max displace", "f"},
    {"desaturate", "b"},
    {"dither", "b"},
    {"premultiply", "b"},
    {"colorclip", "k(rgb|alpha|raw)"},
    {"gamma", "f"},
    {"object space", "-"},
    {"camera space", "-"},
    {"mixed space", "-"},
    {"world space", "-"},
    {"inheritance", "s"},
    {"traversal", "s"},
    {"shadowmap motion", "b"},
    {"shadowmap rebuild", "k(on|off|merge|true|false)"},
    {"shadowmap trace", "?b"},
    {"shadowmap window", "?b"},
    {"shadowmap bias", "f"},
    {"shadowmap only", "-"},
    {"shadowmap", "k(on|off|opengl|detail|true|false)"},
    {"lightmap", "k(on|off|only|true|false)"},
    {"caustic accuracy", "i ?f"},
    {"caustic filter", "k(box|cone|gauss) ?f"},
    {"caustic scale", "c"},
    {"caustic", "b|i"},
    {"globillum accuracy", "i ?f"},
    {"globillum scale", "c"},
    {"globillum", "b|i"},
    {"photonvol accuracy", "i ?f"},
    {"photonvol scale", "c"},
    {"photon trace depth", "i ?i ?i"},
    {"photonmap file", "s|k(off)"},
    {"photonmap only", "?b"},
    {"photonmap rebuild", "b"},
    {"finalgather accuracy", "?k(view) i ?f ?f"},
    {"finalgather file", "s|k(off)|[s]"},
    {"finalgather filter", "i"},
    {"finalgather rebuild", "k(on|off|freeze|true|false)"},
    {"finalgather falloff", "f ?f"},
    {"finalgather trace depth", "i ?i ?i ?i"},
    {"finalgather scale", "c"},
    {"finalgather secondary scale", "c"},
    {"finalgather presample density", "f"},
    {"finalgather", "k(on|off|fastlookup|only|true|false)"},
    {"contour store", "fn"},
    {"contour contrast", "fn"},
    {"state", "fn"},
    {"frame buffer", "i ?s"},
    {"luminance weight", "k(ntsc|color)|c"},
    {"diagnostic samples", "b"},
    {"diagnostic photon", "k(off|density|irradiance) ?f"},
    {"diagnostic grid", "k(off|object|world|camera) ?f"},
    {"diagnostic bsp", "k(off|depth|size)"},
    {"diagnostic finalgather", "b"},
    {"ambientocclusion rays", "i"},
    {"ambientocclusion cache density", "f"},
    {"ambientocclusion cache points", "i"},
    {"ambientocclusion cache", "b"},
    {"ambientocclusion", "b"},
    {"data", "s|k(null)"},
    {"colorprofile", "s"},
    // mi1 view only (display chromaticities and obsolete switches, kept as read)
    {"red", "f f"},
    {"green", "f f"},
    {"blue", "f f"},
    {"white", "f f"},
    {"recursive", "b"},
    {"adaptive", "b"},
    {"memory", "i"},
};

std::vector<std::string_view> split_words(std::string_view s) {
    std::vector<std::string_view> out;
    size_t i = 0;
    while (i < s.size()) {
        size_t j = s.find(' ', i);
        if (j == std::string_view::npos) j = s.size();
        out.push_back(s.substr(i, j - i));
        i = j + 1;
    }
    return out;
}

// Splits `a|k(x|y)|b` at the top-level bars.
std::vector<std::string_view> split_alternatives(std::string_view s) {
    std::vector<std::string_view> out;
    int depth = 0;
    size_t start = 0;
    for (size_t i = 0; i < s.size(); ++i) {
        if (s[i] == '(') ++depth;
        if (s[i] == ')') --depth;
        if (s[i] == '|' && depth == 0) {
            out.push_back(s.substr(start, i - start));
            start = i + 1;
        }
    }
    out.push_back(s.substr(start));
    return out;
}

bool keyword_in(std::string_view list, std::string_view w) {
    for (auto k : split_alternatives(list))
        if (k == w) return true;
    return false;
}

}  // namespace

// Reads one option statement into `o`; returns false if the next token starts none.
bool Parser::option_item(Options& o, bool mi1_view) {
    const Token first = peek();
    if (first.kind == Tok::string) {
        // "string option" value: the last one of a name wins.
        Parameter p = parameter();
        auto it = std::find_if(o.string_options.begin(), o.string_options.end(),
                               [&](const Parameter& q) { return q.name == p.name; });
        if (it != o.string_options.end()) *it = std::move(p);
        else o.string_options.push_back(std::move(p));
        return true;
    }
    if (first.kind != Tok::symbol) return false;
    if (first.is_symbol("attribute")) {
        take();
        o.attributes.push_back(attribute());
        return true;
    }
    if (first.is_symbol("approximate")) {
        // approximate [displace] technique ... all: a global approximation override.
        Approximation a = approximation(true);
        Setting s = setting_of(a.target == "displace" ? "approximate displace" : "approximate", a.loc);
        for (auto& t : a.technique) {
            Value v;
            v.kind = ValueKind::string;
            v.bare = true;
            v.text = t.key;
            v.loc = t.loc;
            s.args.push_back(v);
            for (auto& arg : t.args) s.args.push_back(arg);
        }
        o.settings.push_back(std::move(s));
        return true;
    }
    if (mi1_view && first.is_symbol("transform")) {
        take();
        Setting s = setting_of("transform", first.loc);
        for (int i = 0; i < 16; ++i) s.args.push_back(number_arg("16 numbers of the view transform"));
        o.settings.push_back(std::move(s));
        return true;
    }
    // Longest match over the statement forms: extend the key while a longer form continues it.
    std::string key(first.text());
    auto has_form = [&](const std::string& k) {
        for (const auto& f : kOptionForms)
            if (k == f.key) return true;
        return false;
    };
    auto has_prefix = [&](const std::string& k) {
        for (const auto& f : kOptionForms)
            if (std::strncmp(f.key, k.c_str(), k.size()) == 0 && f.key[k.size()] == ' ') return true;
        return false;
    };
    if (!has_form(key) && !has_prefix(key)) return false;
    take();
    for (;;) {
        const Token& n = peek();
        if (n.kind != Tok::symbol) break;
        std::string longer = key + " " + std::string(n.text());
        if (has_form(longer) || has_prefix(longer)) {
            key = std::move(longer);
            take();
            continue;
        }
        break;
    }
    const OptionForm* form = nullptr;
    for (const auto& f : kOptionForms)
        if (key == f.key) form = &f;
    if (!form) fail_here("the rest of the '" + key + "' statement");
    Setting s = setting_of(key, first.loc);
    std::string_view spec = form->args;
    if (spec == "fn") {
        // `state "s" ()` or `state [ "a" (), "b" () ]`; the first statement of a key in one
        // definition replaces the list, later ones append.
        ShaderList l;
        if (accept(Tok::lbracket)) {
            while (!accept(Tok::rbracket)) {
                l.push_back(function());
                if (!accept(Tok::comma) && !at(Tok::rbracket) && !at_function()) fail_here("',' or ']' in the shader list");
            }
        } else {
            l = function_list();
        }
        auto it = std::find_if(o.shaders.begin(), o.shaders.end(), [&](const auto& p) { return p.first == key; });
        bool append = option_lists_seen_.count(key) != 0;
        option_lists_seen_.insert(key);
        if (it == o.shaders.end()) o.shaders.emplace_back(key, std::move(l));
        else if (append) it->second.insert(it->second.end(), l.begin(), l.end());
        else it->second = std::move(l);
        return true;
    }
    if (spec != "-") {
        for (std::string_view arg : split_words(spec)) {
            bool optional = arg.front() == '?';
            if (optional) arg.remove_prefix(1);
            bool matched = false;
            for (std::string_view alt : split_alternatives(arg)) {
                const Token& t = peek();
                Value v;
                v.loc = t.loc;
                if (alt == "b" && at_boolean()) {
                    v.kind = ValueKind::boolean;
                    v.boolean = boolean("on or off");
                } else if (alt == "i" && t.kind == Tok::integer) {
                    v.kind = ValueKind::number;
                    v.numbers.push_back(static_cast<double>(integer("an integer")));
                } else if (alt == "f" && t.is_number()) {
                    v.kind = ValueKind::number;
                    v.all_integers = t.kind == Tok::integer;
                    v.numbers.push_back(number("a number"));
                } else if (alt == "c" && t.is_number()) {
                    v.kind = ValueKind::number;
                    v.all_integers = false;
                    for (int i = 0; i < 3; ++i) v.numbers.push_back(number("three numbers (r g b)"));
                    if (at_number()) v.numbers.push_back(number("a number"));
                } else if (alt == "s" && t.kind == Tok::string) {
                    v.kind = ValueKind::string;
                    v.text = unescape(take());
                } else if (alt == "[s]" && t.kind == Tok::lbracket) {
                    value_into(v);
                } else if (alt.size() > 3 && alt.substr(0, 2) == "k(" && t.kind == Tok::symbol &&
                           keyword_in(alt.substr(2, alt.size() - 3), t.text())) {
                    v.kind = ValueKind::string;
                    v.bare = true;
                    v.text = std::string(take().text());
                } else {
                    continue;
                }
                s.args.push_back(std::move(v));
                matched = true;
                break;
            }
            if (!matched) {
                if (optional) continue;
                std::string want;
                for (std::string_view alt : split_alternatives(arg)) {
                    if (!want.empty()) want += " or ";
                    if (alt == "b") want += "on/off";
                    else if (alt == "i") want += "an integer";
                    else if (alt == "f") want += "a number";
                    else if (alt == "c") want += "a colour (r g b [a])";
                    else if (alt == "s") want += "a quoted name";
                    else if (alt == "[s]") want += "a list of names";
                    else {
                        std::string ks(alt.substr(2, alt.size() - 3));
                        std::replace(ks.begin(), ks.end(), '|', '/');
                        want += ks;
                    }
                }
                fail_here(want + " after '" + key + "'");
            }
        }
    }
    // `caustic on` and `caustic 3` set different things (the switch and the mode bits).
    if (std::string_view(form->args) == "b|i" && !s.args.empty() && s.args[0].kind == ValueKind::number)
        s.key += " mode";
    // `frame buffer n` statements are one per buffer n, all kept (the last of an n wins later).
    auto it = s.key == "frame buffer" ? o.settings.end() : find_setting(o.settings, s.key);
    if (it != o.settings.end()) *it = std::move(s);
    else o.settings.push_back(std::move(s));
    return true;
}

template <class T> std::unique_ptr<T> Parser::start(ElementKind k, bool incremental, const char* what) {
    take();  // the element keyword
    current_block_ = element_kind_name(k);
    Token t = peek();
    std::string n = scoped(name(what));
    if (incremental) {
        if (T* old = db_.find_as<T>(n, k)) return std::make_unique<T>(*old);
        diags_.error(t.loc, "undefined-element",
                     std::string("incremental change of ") + element_kind_name(k) + " \"" + n + "\", which is not defined");
    }
    auto e = std::make_unique<T>();
    e->name = std::move(n);
    e->loc = t.loc;
    return e;
}
template std::unique_ptr<Light> Parser::start<Light>(ElementKind, bool, const char*);
template std::unique_ptr<Material> Parser::start<Material>(ElementKind, bool, const char*);
template std::unique_ptr<Instance> Parser::start<Instance>(ElementKind, bool, const char*);
template std::unique_ptr<InstGroup> Parser::start<InstGroup>(ElementKind, bool, const char*);
template std::unique_ptr<Object> Parser::start<Object>(ElementKind, bool, const char*);
template std::unique_ptr<Assembly> Parser::start<Assembly>(ElementKind, bool, const char*);

void Parser::options(bool incremental) {
    auto o = start<Options>(ElementKind::options, incremental, "an options name");
    option_lists_seen_.clear();
    while (!at_symbol("end")) {
        if (!option_item(*o, false)) fail_here("an option statement or 'end options'");
    }
    expect_end("options");
    current_block_.clear();
    insert(std::move(o));
}

void Parser::output_statement(Camera& c) {
    Token kw = take();
    Output out;
    out.loc = kw.loc;
    if (accept_symbol("colorprofile")) out.colorprofile = name("a colour profile name");
    auto set_type = [&](std::string t) {
        if (!t.empty() && (t[0] == '+' || t[0] == '-')) {
            out.filter = t[0];
            t.erase(0, 1);
        }
        out.type = std::move(t);
    };
    if (at_function()) {
        out.is_shader = true;
        out.shader = function();
        c.outputs.push_back(std::move(out));
        return;
    }
    if (!at(Tok::string)) {
        if (!out.colorprofile.empty()) fail_here("an output type, format or shader");
        c.outputs.clear();  // a bare `output` clears the list
        return;
    }
    std::string s1 = unescape(take());
    if (at_function()) {
        set_type(s1);
        out.is_shader = true;
        out.shader = function();
        c.outputs.push_back(std::move(out));
        return;
    }
    if (!at(Tok::string)) fail_here("an image format and file name after 'output'");
    std::string s2 = unescape(take());
    // Output parameters come between the format and the file name.
    for (;;) {
        const Token t = peek();
        if (t.is_symbol("quality") || t.is_symbol("dpi")) {
            take();
            Setting s = setting_of(std::string(t.text()), t.loc);
            s.args.push_back(number_arg("a number"));
            out.params.push_back(std::move(s));
        } else if (t.is_symbol("even") || t.is_symbol("odd") || t.is_symbol("dod")) {
            take();
            out.params.push_back(setting_of(std::string(t.text()), t.loc));
        } else if (t.is_symbol("compress") || t.is_symbol("compression")) {
            take();
            Setting s = setting_of("compress", t.loc);
            Value v;
            v.loc = peek().loc;
            v.kind = ValueKind::string;
            v.text = name("a compression name (none, piz, zip, rle, pxr24)");
            s.args.push_back(std::move(v));
            out.params.push_back(std::move(s));
        } else {
            break;
        }
    }
    if (at(Tok::string)) {
        set_type(s1);
        out.format = std::move(s2);
        out.file = unescape(take());
    } else {
        if (!out.params.empty()) fail_here("the output file name");
        out.type = "rgba";
        out.format = std::move(s1);
        out.file = std::move(s2);
    }
    c.outputs.push_back(std::move(out));
}

void Parser::framebuffer_statement(Camera& c) {
    static const char* attrs[] = {"datatype", "filename", "filetype", "filtering", "colorprofile",
                                  "compression", "field", "quality", "dod", "dpi", "primary",
                                  "useopacity", "useprimary", "user", "premultiplied", "gamma", "matte"};
    Token kw = take();
    Framebuffer fb;
    fb.loc = kw.loc;
    fb.name = name("a framebuffer name");
    for (;;) {
        const Token t = peek();
        bool known = false;
        for (const char* a : attrs) known = known || t.is_symbol(a);
        if (!known) break;
        take();
        Setting s = setting_of(std::string(t.text()), t.loc);
        setting_args(s);
        if (s.args.empty()) fail_here("a value for framebuffer attribute '" + s.key + "'");
        fb.attributes.push_back(std::move(s));
    }
    auto it = std::find_if(c.framebuffers.begin(), c.framebuffers.end(),
                           [&](const Framebuffer& f) { return f.name == fb.name; });
    if (it != c.framebuffers.end()) *it = std::move(fb);
    else c.framebuffers.push_back(std::move(fb));
}

bool Parser::camera_item(Camera& c, bool& seen_lens, bool& seen_volume, bool& seen_env, bool& seen_output) {
    const Token t = peek();
    if (t.kind != Tok::symbol) return false;
    std::string_view w = t.text();
    // `lens on`, `volume off`, `output on` are option switches (mi1 views mix both kinds).
    if ((w == "lens" || w == "volume" || w == "output" || w == "environment") &&
        (ts_.peek2().is_symbol("on") || ts_.peek2().is_symbol("off") || ts_.peek2().is_symbol("true") ||
         ts_.peek2().is_symbol("false")))
        return false;
    if (w == "output") {
        if (!seen_output) c.outputs.clear();  // a definition's first output replaces the list
        seen_output = true;
        output_statement(c);
    } else if (w == "framebuffer") {
        framebuffer_statement(c);
    } else if (w == "lens") {
        take();
        shader_list_statement(c.lens, seen_lens);
    } else if (w == "volume") {
        take();
        shader_list_statement(c.volume, seen_volume);
    } else if (w == "environment") {
        take();
        shader_list_statement(c.environment, seen_env);
    } else if (w == "focal") {
        take();
        if (accept_symbol("infinity")) {
            c.orthographic = true;
            c.focal = 1;
        } else {
            c.orthographic = false;
            c.focal = number("a focal distance or 'infinity'");
        }
    } else if (w == "aperture") {
        take();
        c.aperture = number("an aperture (film width)");
    } else if (w == "aspect") {
        take();
        Token a = peek();
        c.aspect = number("an aspect ratio (width / height)");
        if (!(*c.aspect > 0)) diags_.error(a.loc, "bad-value", "aspect ratio must be positive, found " + describe(a));
    } else if (w == "resolution") {
        take();
        Token a = peek();
        c.xres = integer("the image width in pixels");
        Token b = peek();
        c.yres = integer("the image height in pixels");
        const int64_t max_res = 1 << 20;
        if (c.xres <= 0 || c.xres > max_res)
            diags_.error(a.loc, "bad-value", "image width must be 1.." + std::to_string(max_res) + ", found " + describe(a));
        if (c.yres <= 0 || c.yres > max_res)
            diags_.error(b.loc, "bad-value", "image height must be 1.." + std::to_string(max_res) + ", found " + describe(b));
    } else if (w == "offset") {
        take();
        c.offset_x = number("an x offset in pixels");
        c.offset_y = number("a y offset in pixels");
    } else if (w == "window") {
        take();
        std::array<int64_t, 4> win{};
        for (auto& v : win) v = integer("four integers xl yl xh yh");
        c.window = win;
    } else if (w == "clip") {
        take();
        Token a = peek();
        c.clip_near = number("the near clipping distance");
        c.clip_far = number("the far clipping distance");
        if (!(c.clip_near < c.clip_far))
            diags_.error(a.loc, "bad-value", "clip near distance must be less than the far distance");
    } else if (w == "dof") {
        take();
        std::array<double, 2> d{};
        d[0] = number("the focus distance");
        d[1] = number("the lens radius");
        c.dof = d;
    } else if (w == "frame") {
        take();
        c.frame = integer("a frame number");
        if (at_number()) c.frame_time = number("a frame time");
    } else if (w == "field") {
        if (!ts_.peek2().is(Tok::integer)) return false;  // `field off|even|odd` is an option
        take();
        c.field = integer("a field number");
    } else if (w == "data") {
        take();
        if (accept_symbol("null")) c.data.clear();
        else c.data = ref(name("a data name"));
    } else if (w == "pass") {
        take();
        Setting s = setting_of("pass", t.loc);
        setting_args(s, {"null", "prep", "samples", "merge", "delete", "read", "write"});
        if (at_function()) {
            ShaderCall sc = function();
            Value v;
            v.kind = ValueKind::string;
            v.loc = sc.loc;
            v.text = sc.is_reference() ? sc.reference : sc.declaration;
            s.args.push_back(std::move(v));
        }
        c.passes.push_back(std::move(s));
    } else if (w == "attribute") {
        take();
        c.attributes.push_back(attribute());
    } else {
        return false;
    }
    return true;
}

void Parser::camera(bool incremental) {
    auto c = start<Camera>(ElementKind::camera, incremental, "a camera name");
    bool l = false, v = false, e = false, o = false;
    while (!at_symbol("end")) {
        if (!camera_item(*c, l, v, e, o)) fail_here("a camera statement (output, focal, aperture, resolution, ...) or 'end camera'");
    }
    expect_end("camera");
    current_block_.clear();
    insert(std::move(c));
}

// ---------------------------------------------------------------- mi1 frames

void Parser::frame_block() {
    Token kw = take();
    if (frame_.active) {
        diags_.error(kw.loc, "syntax", "'frame' inside frame " + std::to_string(frame_.number) + "; expected 'end frame' first");
        throw ParseError{};
    }
    frame_ = Mi1Frame{};
    frame_.active = true;
    frame_.loc = kw.loc;
    frame_.number = integer("a frame number");
    if (at_number()) frame_.time = number("a frame time");
}

void Parser::view_block() {
    Token kw = take();
    if (!frame_.active) {
        diags_.error(kw.loc, "syntax", "'view' outside a frame; mi1 views belong inside 'frame N ... end frame'");
        throw ParseError{};
    }
    if (frame_.has_view) {
        diags_.error(kw.loc, "syntax", "a second 'view' in frame " + std::to_string(frame_.number));
        throw ParseError{};
    }
    current_block_ = "view";
    std::string prefix = "frame" + std::to_string(frame_.number) + "::";
    auto cam = std::make_unique<Camera>();
    cam->name = prefix + "camera";
    cam->loc = kw.loc;
    cam->frame = frame_.number;
    cam->frame_time = frame_.time;
    auto opt = std::make_unique<Options>();
    opt->name = prefix + "options";
    opt->loc = kw.loc;
    bool l = false, v = false, e = false, o = false;
    option_lists_seen_.clear();
    while (!at_symbol("end")) {
        if (at_symbol("samples") && ts_.peek2().is(Tok::integer)) {
            // mi1 views take `min samples` and `max samples`; mental ray ignores `samples n` here.
            Token t = take();
            while (at(Tok::integer)) take();
            diags_.warning(t.loc, "ignored", "'samples' is ignored in a mi1 view; use 'min samples' and 'max samples'");
            continue;
        }
        if (camera_item(*cam, l, v, e, o)) continue;
        if (option_item(*opt, true)) continue;
        fail_here("a view statement (output, resolution, aperture, samples, ...) or 'end view'");
    }
    expect_end("view");
    current_block_.clear();
    opt->settings.insert(opt->settings.begin(), setting_of("camera space", kw.loc));
    frame_.has_view = true;
    db_.insert(std::move(cam));
    db_.insert(std::move(opt));
}

void Parser::end_frame() {
    Token kw = take();
    take();  // `frame`
    if (!frame_.active) {
        diags_.error(kw.loc, "syntax", "'end frame' without a matching 'frame'");
        return;
    }
    std::string prefix = "frame" + std::to_string(frame_.number) + "::";
    if (!frame_.has_view) {
        diags_.error(kw.loc, "missing-view", "frame " + std::to_string(frame_.number) + " has no 'view'; it cannot be rendered");
        frame_ = Mi1Frame{};
        return;
    }
    // mi1 geometry and lights are in camera space: each becomes an identity instance under a
    // synthetic root, with the camera at the origin.
    auto root = std::make_unique<InstGroup>();
    root->name = prefix + "root";
    root->loc = frame_.loc;
    auto ci = std::make_unique<Instance>();
    ci->name = prefix + "camera_instance";
    ci->item = prefix + "camera";
    ci->loc = frame_.loc;
    root->members.push_back(ci->name);
    db_.insert(std::move(ci));
    for (const auto& m : frame_.members) {
        if (!db_.find(m)) continue;  // deleted meanwhile
        auto inst = std::make_unique<Instance>();
        inst->name = prefix + "instance::" + m;
        inst->item = m;
        inst->loc = frame_.loc;
        root->members.push_back(inst->name);
        db_.insert(std::move(inst));
    }
    db_.insert(std::move(root));
    RenderJob job;
    job.dialect = RenderJob::Dialect::mi1;
    job.loc = frame_.loc;
    job.root = prefix + "root";
    job.camera_instance = prefix + "camera_instance";
    job.options = prefix + "options";
    job.frame = frame_.number;
    job.time = frame_.time;
    frame_ = Mi1Frame{};
    finish_render(job);
}

}  // namespace mirage
