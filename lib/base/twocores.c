/* twocores.c - one job in two halves on two cores (twocores.h). */
#include <pthread.h>
#include <unistd.h>
#include "twocores.h"

int twocores_run(void *(*fn)(void *), void *here, void *there, int large)
{
    pthread_t thread;
    if (!large || sysconf(_SC_NPROCESSORS_ONLN) < 2 || pthread_create(&thread, NULL, fn, there) != 0)
        return 0;
    fn(here);
    pthread_join(thread, NULL);
    return 1;
}
