// SPDX-License-Identifier: Apache-2.0
// kdtrav trace MESH --rays RAYS.bin --out HITS.bin [--threads N]: batch tracing, one hit
// record per ray in ray order (support/ray_file.hpp).
#include <iostream>

#include "args.hpp"
#include "commands.hpp"
#include "json_output.hpp"
#include "mesh_input.hpp"
#include "ray_file.hpp"
#include "table.hpp"
#include "tracing.hpp"

namespace kdtrav::tool {

int cmd_trace(const std::vector<std::string>& args) {
    const CommandSpec spec{
        "trace",
        {"MESH"},
        1,
        "Trace every ray of a ray file against MESH and write one hit record per ray, in order.",
        {{"--rays", "", "RAYS.bin", "ray file: 32-byte records ox oy oz dx dy dz tmin tmax, float32 LE", true},
         {"--out", "-o", "HITS.bin",
          "hit file to write: 8-byte records t:float32 prim:uint32, prim 0xFFFFFFFF on a miss", true},
         variant_option(),
         {"--any-hit", "", "", "any-hit queries: stop at the first hit found (t and prim of that hit)"},
         threads_option(),
         isa_option(false),
         method_option(),
         json_option()},
        "prim is the triangle's index in mesh file order. Malformed rays (NaN or infinite components, a zero\n"
        "direction, tmin > tmax or tmin < 0) are answered as misses. The hits do not depend on --threads; a\n"
        "stream variant (stream-K) traces each thread's rays K at a time."};
    const ParsedArgs parsed = parse_args(spec, args);
    if (parsed.help) {
        print_help(spec, std::cout);
        return kExitOk;
    }
    const std::string rays_path = parsed.required("--rays");
    const std::string out_path = parsed.required("--out");
    const std::string variant = variant_from(parsed);
    const Query query = parsed.flag("--any-hit") ? Query::any_hit : Query::closest_hit;
    const unsigned threads = threads_from(parsed);
    const Isa isa = isas_from(parsed, false).front();

    std::vector<Ray> rays;
    std::string error;
    if (!support::read_rays(rays_path, rays, error)) throw Failure(error);
    const Input input = load_input(parsed.positionals[0], build_config_from(parsed), true);
    const support::Mesh& mesh = input.mesh;
    const support::BuiltScene& scene = input.scene;
    std::vector<Hit> hits;
    const bench::Seconds seconds = trace_batch(scene, variant, query, rays, hits, threads, isa);
    if (!support::write_hits(out_path, hits, error)) throw Failure(error);

    // check_ray names the rays every variant answers with a miss; the first one is
    // reported by its record index, so that it can be found in the file.
    std::size_t found = 0, malformed = 0, first_malformed = 0;
    for (std::size_t i = 0; i < rays.size(); ++i) {
        found += hits[i].found();
        if (check_ray(rays[i]) == Status::invalid_ray && malformed++ == 0) first_malformed = i;
    }
    const auto mrays = [&](double s) { return s > 0 ? rays.size() / s / 1e6 : 0.0; };
    Table t;
    t.add_row({"rays", count(rays.size())});
    t.add_row({"hits", count(found)});
    if (malformed)
        t.add_row({"malformed rays (misses)", count(malformed) + ", the first is ray " + count(first_malformed)});
    t.add_row({"variant", variant + (query == Query::any_hit ? ", any hit" : ", closest hit")});
    t.add_row({"threads", count(threads)});
    t.add_row({"instruction set",
               std::string(isa_name(isa)) + " (leafblock-direction's leaf loop, the packet variants' lanes)"});
    t.add_row({"build time", input.from_image() ? "none (tree image)" : fixed(scene.build_seconds, 3) + " s wall"});
    t.add_row({"trace time", fixed(seconds.cpu, 3) + " s CPU, " + fixed(seconds.wall, 3) + " s wall"});
    t.add_row(
        {"rays per second", fixed(mrays(seconds.cpu), 3) + " M (CPU), " + fixed(mrays(seconds.wall), 3) + " M (wall)"});
    t.add_row({"hit file", out_path});
    t.print(text_stream(parsed));
    if (wants_json(parsed)) {
        JsonWriter j(std::cout);
        begin_document(j, "trace").field("mesh", mesh.name).field("triangles", mesh.triangles.size());
        j.field("variant", variant).field("query", query_name(query)).field("threads", threads);
        j.field("isa", isa_name(isa)).field("rays", rays.size());
        j.field("hits", found).field("malformed_rays", malformed).field("build_wall_seconds", scene.build_seconds);
        j.field("trace_cpu_seconds", seconds.cpu).field("trace_wall_seconds", seconds.wall);
        j.field("cpu_mrays_per_second", mrays(seconds.cpu)).field("wall_mrays_per_second", mrays(seconds.wall));
        j.field("hit_file", out_path).end_object();
    }
    return kExitOk;
}

}  // namespace kdtrav::tool
