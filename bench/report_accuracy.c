/* report_accuracy.c - one simulated experiment through the library, and its
 * accuracy table (make report GRADE=nav|mems MODE=noisy|ideal SEED=n). */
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
    if (getenv("ZERO")) s.truth_mode = SC_SIM_TRUTH_ZERO;
    if (getenv("CONST")) sc_sim_temp_constant(&s.temp, 25.0);
    if (getenv("STATIC")) { sc_sim_plan_clear(&s); sc_sim_plan_static(&s, 600.0); }
    sc_config_default(&c, s.grade);
    if (run_sim(&s, &c, o) != 0) {
        fprintf(stderr, "run failed\n");
        return 1;
    }
    run_sim_print(o);
    return 0;
}
