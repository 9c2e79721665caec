/* A timer around EDMD "Single" (Smallenburg, github.com/FSmallenburg/EDMD), built from its
 * unmodified source: this file includes mdSingle.c with its main() renamed, and runs its own
 * loop instead. Same measurement as `granrheo bench-rigid`: an fcc lattice of 4 n^3 grains at
 * packing fraction phi, melted for 20 collisions per grain, then timed over k per grain.
 *   edmd_timer N K [PHI]   (N grains, 4 n^3; K collisions per grain timed; PHI default 0.3)
 * Prints edmd grains=N collisions_per_second=R.
 * Build (compare_edmd.sh does it): gcc -O3 -march=native -I EDMD/Single edmd_timer.c -lm */
#define main edmd_original_main
#include "mdSingle.c"
#undef main
#include <time.h>

static double seconds_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

int main(int argc, char** argv) {
  if (argc < 3) {
    fprintf(stderr, "usage: edmd_timer N K [PHI]\n");
    return 2;
  }
  N = atoi(argv[1]);
  const double k = atof(argv[2]);
  if (argc > 3) packfrac = atof(argv[3]);
  initialconfig = 1; /* fcc at packfrac */
  maxtime = 1e300;
  init();
  const unsigned int melt = 20u * (unsigned int)N, measured = (unsigned int)(k * N);
  while (colcounter < melt) step();
  const double t0 = seconds_now();
  while (colcounter < melt + measured) step();
  const double wall = seconds_now() - t0;
  printf("edmd grains=%d collisions_per_second=%g\n", N, (double)(colcounter - melt) / wall);
  return 0;
}
