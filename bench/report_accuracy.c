/* report_accuracy.c - one simulated experiment through the library, and its
 * accuracy table (make report GRADE=nav|mems MODE=noisy|ideal SEED=n PROFILE=self-heating|
 * chamber|single-exp|ramp|constant). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "run_sim.h"

int main(int argc, char **argv)
{
    sc_sim_config_t s;
    sc_config_t c;
    run_sim_out_t *o = malloc(sizeof *o);
    int mems = argc > 1 && strcmp(argv[1], "mems") == 0;
    int ideal = argc > 2 && strcmp(argv[2], "ideal") == 0;
    sc_sim_config_default(&s);
    if (ideal) {
        sc_sim_config_ideal(&s);
    }
    s.grade = mems ? SC_GRADE_MEMS : SC_GRADE_NAV;
    s.seed = argc > 3 ? strtoull(argv[3], NULL, 10) : 1;
    if (argc > 4) {
        const char *p = argv[4];
        if (strcmp(p, "chamber") == 0) {
            sc_sim_temp_chamber(&s.temp);
        } else if (strcmp(p, "single-exp") == 0) {
            sc_sim_temp_single_exp(&s.temp);
        } else if (strcmp(p, "ramp") == 0) {
            sc_sim_temp_ramp(&s.temp, 0.005);
        } else if (strcmp(p, "constant") == 0) {
            sc_sim_temp_constant(&s.temp, 25.0);
        } else if (strcmp(p, "self-heating") != 0) {
            fprintf(stderr, "unknown profile %s\n", p);
            return 2;
        }
    }
#if SC_WITH_LEVER
    s.with_lever = 1;
#endif
#if SC_WITH_GSENS
    s.with_gsens = 1;
#endif
    sc_config_default(&c, s.grade);
    if (run_sim(&s, &c, o) != 0) {
        fprintf(stderr, "run failed\n");
        return 1;
    }
    run_sim_print(o);
    return 0;
}
