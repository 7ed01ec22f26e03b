// maintplan program for target valve: 10 manipulation primitives
// compiled from sequence.json (solver dp, cost 21.531 s)
// The header names the outputs of `make demo` in demo_out/: run it first, then
// `maintplan compile-dsl --check sample_assemblies/valve/program.mpl` (or --run --dry-run demo_out/voxelmap.json).
// Regenerate: `maintplan compile-dsl demo_out/sequence.json [--paths demo_out/paths.json] -o sample_assemblies/valve/program.mpl`.
program valve;
assembly "assembly.yaml";
relgraph "../../demo_out/relgraph.json";
mpset "../../demo_out/mpset.json";
beliefs "../../demo_out/beliefs.json";
scene "scene.yaml";
robot "ur5";
target valve;
units m, N, Nm, rad;

tool gr.ah "air-hose gripper: presses the push-in collet and pulls";
tool sd.M4 "screwdriver with the bit for that metric thread";
tool gr.3f "three-finger centric gripper for screws and pins";
tool gr.2f "two-finger parallel gripper";

pose airhose_3.pull.approach = [0.018, 0.01, 0.07];
pose airhose_3.pull.target = [0.018, 0.01, 0.09];
pose airhose_1.pull.approach = [-0.018, 0.01, 0.07];
pose airhose_1.pull.target = [-0.018, 0.01, 0.09];
pose screw_1.twist.approach = [-0.022, -0.012, 0.0274];
pose screw_1.twist.target = [-0.022, -0.012, 0.0354];
pose screw_3.twist.approach = [0, -0.012, 0.0274];
pose screw_3.twist.target = [0, -0.012, 0.0354];
pose screw_2.twist.approach = [0.022, -0.012, 0.0274];
pose screw_2.twist.target = [0.022, -0.012, 0.0354];
pose screw_2.pull.approach = [0.022, -0.012, 0.0354];
pose screw_2.pull.target = [0.022, -0.012, 0.0954];
pose screw_3.pull.approach = [0, -0.012, 0.0354];
pose screw_3.pull.target = [0, -0.012, 0.0954];
pose screw_1.pull.approach = [-0.022, -0.012, 0.0354];
pose screw_1.pull.target = [-0.022, -0.012, 0.0954];
pose connector.pull.approach = [0, 0.009, 0.05];
pose connector.pull.target = [0, 0.009, 0.08];
pose valve.pull.approach = [0, 0, 0.035];
pose valve.pull.target = [0, 0, 0.055];

// act only if vision confirms valve
if belief(valve) >= 0.9 {
    // step 1: pull:airhose_3 (travel 0.00 s, tool change 0.00 s)
    move to airhose_3.pull.approach;
    pull airhose_3 with gr.ah from airhose_3.pull.approach to airhose_3.pull.target along [0, 0, 1] force 60 : fits(airhose_3) -> free(airhose_3);

    // step 2: pull:airhose_1 (travel 0.16 s, tool change 0.00 s)
    move to airhose_1.pull.approach;
    pull airhose_1 with gr.ah from airhose_1.pull.approach to airhose_1.pull.target along [0, 0, 1] force 60 : fits(airhose_1) -> free(airhose_1);

    // step 3: twist:screw_1 (travel 0.27 s, tool change 8.00 s)
    move to screw_1.twist.approach;
    twist screw_1 with sd.M4 from screw_1.twist.approach to screw_1.twist.target along [0, 0, 1] force 30 torque 2.9 rotate 71.807832 : rot(screw_1) -> fits(screw_1);

    // step 4: twist:screw_3 (travel 0.09 s, tool change 0.00 s)
    move to screw_3.twist.approach;
    twist screw_3 with sd.M4 from screw_3.twist.approach to screw_3.twist.target along [0, 0, 1] force 30 torque 2.9 rotate 71.807832 : rot(screw_3) -> fits(screw_3);

    // step 5: twist:screw_2 (travel 0.09 s, tool change 0.00 s)
    move to screw_2.twist.approach;
    twist screw_2 with sd.M4 from screw_2.twist.approach to screw_2.twist.target along [0, 0, 1] force 30 torque 2.9 rotate 71.807832 : rot(screw_2) -> fits(screw_2);

    // step 6: pull:screw_2 (travel 0.00 s, tool change 8.00 s)
    move to screw_2.pull.approach;
    pull screw_2 with gr.3f from screw_2.pull.approach to screw_2.pull.target along [0, 0, 1] force 20 : fits(screw_2) -> free(screw_2);

    // step 7: pull:screw_3 (travel 0.26 s, tool change 0.00 s)
    move to screw_3.pull.approach;
    pull screw_3 with gr.3f from screw_3.pull.approach to screw_3.pull.target along [0, 0, 1] force 20 : fits(screw_3) -> free(screw_3);

    // step 8: pull:screw_1 (travel 0.26 s, tool change 0.00 s)
    move to screw_1.pull.approach;
    pull screw_1 with gr.3f from screw_1.pull.approach to screw_1.pull.target along [0, 0, 1] force 20 : fits(screw_1) -> free(screw_1);

    // step 9: pull:connector (travel 0.22 s, tool change 4.00 s)
    move to connector.pull.approach;
    pull connector with gr.2f from connector.pull.approach to connector.pull.target along [0, 0, 1] force 40 : lin(connector) -> free(connector);

    // step 10: pull:valve (travel 0.18 s, tool change 0.00 s)
    move to valve.pull.approach;
    pull valve with gr.2f from valve.pull.approach to valve.pull.target along [0, 0, 1] force 40 : agpp(valve) -> free(valve);
} else {
    abort "valve not confirmed by vision (belief below 0.9)";
}
