// The core clock, from a chain of 2e9 dependent integer adds (one per cycle).
// gcc -O2 clock.c -o clock && ./clock
#include <stdio.h>
#include <time.h>
int main(){ struct timespec a,b; long n=2000000000L; long x=0;
clock_gettime(CLOCK_MONOTONIC,&a);
__asm__ volatile("1: add $1, %0\n add $1, %0\n add $1, %0\n add $1, %0\n sub $4, %1\n jnz 1b" : "+r"(x), "+r"(n));
clock_gettime(CLOCK_MONOTONIC,&b);
double s=(b.tv_sec-a.tv_sec)+(b.tv_nsec-a.tv_nsec)*1e-9; printf("%.2f GHz (2e9 dependent adds)\n", 2e9/s/1e9); return 0;}
