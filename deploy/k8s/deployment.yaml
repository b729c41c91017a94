# The planner: vsplan-server replicas behind the Service (service.yaml). Each
# pod plans on its own worker processes; plans are stateless CPU work, so the
# fleet scales by replicas (hpa.yaml). Planners run no executions
# (VSPLAN_DDS_CONFIG none: their execution routes answer 503
# dds_unavailable); the one executor does (executor.yaml). Non-root,
# read-only root filesystem (the server writes nothing; /tmp is an emptyDir
# for the libraries that want one), no privilege escalation, all
# capabilities dropped.
#
# Production settings (README, "Deployment"): the bearer token from the
# Secret vsplan-api (create it: kubectl create secret generic vsplan-api
# --from-literal=token=$(openssl rand -hex 32)); a per-client rate limit
# (clients reaching the pods directly; behind an ingress, limit there);
# worker memory capped so that both workers and the server fit the pod's
# limit (2 x 384 MiB + the server's ~40 MB < 1 GiB: a plan that needs more
# is answered 507, the pod is not OOM-killed); the drain deadline inside
# the termination grace period.
#
# Requests and limits, measured: a server with 2 workers idles at ~57 MB RSS
# (server 19 MB, workers 15-23 MB each) and a plan costs 10-100 ms of one
# core; the limit leaves room for the per-worker memory cap of the server's
# hardening flags.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: vsplan
  labels: {app.kubernetes.io/name: vsplan, app.kubernetes.io/component: planner}
spec:
  replicas: 2
  selector:
    matchLabels: {app.kubernetes.io/name: vsplan, app.kubernetes.io/component: planner}
  template:
    metadata:
      labels: {app.kubernetes.io/name: vsplan, app.kubernetes.io/component: planner}
    spec:
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        seccompProfile: {type: RuntimeDefault}
      terminationGracePeriodSeconds: 30
      containers:
        - name: vsplan-server
          image: vsplan:0.1.0
          imagePullPolicy: IfNotPresent
          ports:
            - {name: http, containerPort: 8080}
          env:
            - {name: VSPLAN_HOST, value: "0.0.0.0"}
            - {name: VSPLAN_PORT, value: "8080"}
            - {name: VSPLAN_WORKERS, value: "2"}
            - {name: VSPLAN_DDS_CONFIG, value: "none"}
            - {name: VSPLAN_WORKER_MEMORY_BYTES, value: "402653184"}
            - {name: VSPLAN_MAX_CONNECTIONS, value: "1024"}
            - {name: VSPLAN_MAX_PLAN_TIME_MS, value: "2000"}
            - {name: VSPLAN_RATE_LIMIT_RPS, value: "20"}
            - {name: VSPLAN_RATE_LIMIT_BURST, value: "40"}
            - {name: VSPLAN_DRAIN_TIMEOUT_MS, value: "20000"}
            - name: VSPLAN_API_TOKEN
              valueFrom:
                secretKeyRef: {name: vsplan-api, key: token}
          resources:
            requests: {cpu: 500m, memory: 128Mi}
            limits: {cpu: "2", memory: 1Gi}
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities: {drop: [ALL]}
          livenessProbe:
            httpGet: {path: /healthz, port: http}
            periodSeconds: 10
            timeoutSeconds: 2
            failureThreshold: 3
          readinessProbe:
            httpGet: {path: /readyz, port: http}
            periodSeconds: 5
            timeoutSeconds: 2
            failureThreshold: 2
          volumeMounts:
            - {name: tmp, mountPath: /tmp}
      volumes:
        - name: tmp
          emptyDir: {medium: Memory, sizeLimit: 16Mi}
