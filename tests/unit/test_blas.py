"""one_blas_thread: BLAS on one thread inside, the setting restored after."""

from threadpoolctl import threadpool_info, threadpool_limits

from biqs.solvers.blas import one_blas_thread


def _blas_threads():
    return {lib["filepath"]: lib["num_threads"] for lib in threadpool_info()
            if lib["user_api"] == "blas"}


def test_one_thread_inside_and_restored_after():
    with threadpool_limits(limits=2, user_api="blas"):
        before = _blas_threads()
        with one_blas_thread():
            assert set(_blas_threads().values()) == {1}
        assert _blas_threads() == before

        @one_blas_thread()
        def inside():
            return set(_blas_threads().values())
        assert inside() == {1} and _blas_threads() == before
