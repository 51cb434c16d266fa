/* twocores.h - run one job in two halves at once, on two cores, when the
 * job is large and the machine has them (the index's CRC and unit-length
 * check on open, the query scan). */
#ifndef MOCAPIDX_TWOCORES_H
#define MOCAPIDX_TWOCORES_H

/* Run fn(here) on this thread while fn(there) runs on another, when large
 * is true, two processors are online and a thread can be had; return 1
 * once both have run, else 0 having run neither (the caller then does the
 * whole job on one core). */
int twocores_run(void *(*fn)(void *), void *here, void *there, int large);

#endif
