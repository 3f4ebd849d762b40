# Kubernetes Indexed Job: 8 pods, each a shard of the map job (JOB_COMPLETION_INDEX is set by
# Kubernetes; CANYON_SHARD_COUNT must equal `completions`). The store is a ReadWriteMany volume.
# When the Job completes, run the merge Job below (or `canyon store merge /store` by hand).
apiVersion: batch/v1
kind: Job
metadata:
  name: canyon-map
spec:
  completionMode: Indexed
  completions: 8
  parallelism: 8
  backoffLimitPerIndex: 2   # Kubernetes >= 1.28; a failed shard is retried, others are kept
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: map
          image: registry.example.org/canyon:0.1.0
          args: ["map", "/jobs/city.toml", "--store", "/store", "--no-progress"]
          env:
            - name: CANYON_SHARD_COUNT
              value: "8"
            - name: OMP_NUM_THREADS
              value: "2"
          resources:
            requests: {cpu: "2", memory: 4Gi}
            limits: {cpu: "2", memory: 8Gi}
          volumeMounts:
            - {name: store, mountPath: /store}
            - {name: jobs, mountPath: /jobs, readOnly: true}
      volumes:
        - name: store
          persistentVolumeClaim: {claimName: canyon-store}
        - name: jobs
          configMap: {name: canyon-jobs}
---
apiVersion: batch/v1
kind: Job
metadata:
  name: canyon-merge
spec:
  template:
    spec:
      restartPolicy: OnFailure
      containers:
        - name: merge
          image: registry.example.org/canyon:0.1.0
          args: ["store", "merge", "/store"]
          volumeMounts:
            - {name: store, mountPath: /store}
      volumes:
        - name: store
          persistentVolumeClaim: {claimName: canyon-store}
